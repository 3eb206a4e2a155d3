// phm._core.prognostics: the RUL estimator (fit on run-to-failure units, predict with an
// interval) and the RUL metrics, docs/prognostics.md.
#include "common.hpp"

#include <phm/prognostics.hpp>

namespace phm::python {
namespace {

using namespace phm::prognostics;

/// A unit from a dict {"name", "time", "features", "complete" (optional, default True)}.
UnitHistory unit_from(const py::handle& object, std::size_t index) {
  const std::string where = "phm.prognostics: unit " + std::to_string(index);
  PHM_CHECK(py::isinstance<py::dict>(object), where.c_str(), "expected a dict with \"name\", \"time\", \"features\"");
  const auto d = py::reinterpret_borrow<py::dict>(object);
  for (const char* key : {"name", "time", "features"})
    PHM_CHECK(d.contains(key), where.c_str(), "missing key \"", key, "\"");
  UnitHistory u;
  u.name = py::str(d["name"]).cast<std::string>();
  u.time = d["time"].cast<Vector>();
  u.features = d["features"].cast<Matrix>();
  u.complete = d.contains("complete") ? d["complete"].cast<bool>() : true;
  return u;
}

Fleet fleet_from(const py::sequence& units, const std::vector<std::string>& feature_names) {
  Fleet fleet;
  fleet.feature_names = feature_names;
  for (std::size_t i = 0; i < units.size(); ++i) fleet.units.push_back(unit_from(units[i], i));
  return fleet;
}

py::dict prediction_dict(const RulPrediction& p) {
  return py::dict(py::arg("unit") = p.unit, py::arg("time") = p.time, py::arg("rul") = p.rul,
                  py::arg("lower") = p.lower, py::arg("upper") = p.upper,
                  py::arg("status") = std::string(to_string(p.status)), py::arg("mean") = p.mean,
                  py::arg("level") = p.level, py::arg("indicator") = p.indicator, py::arg("threshold") = p.threshold,
                  py::arg("model") = p.model);
}

RulEstimatorOptions make_options(const std::string& indicator, const std::string& indicator_feature,
                                 const std::string& model, const std::vector<std::string>& candidates, double level,
                                 Index baseline_rows, double baseline_fraction, const std::string& smoothing,
                                 Index smoothing_window, double point_quantile, const std::string& calibration,
                                 double horizon_factor, Index samples, std::uint64_t seed, unsigned threads) {
  RulEstimatorOptions o;
  o.indicator = indicator_kind_from_string(indicator);
  o.indicator_feature = indicator_feature;
  o.model = model_kind_from_string(model);
  for (const auto& c : candidates) o.candidates.push_back(model_kind_from_string(c));
  o.level = level;
  o.baseline.rows = baseline_rows;
  o.baseline.fraction = baseline_fraction;
  o.smoothing.kind = smoothing_kind_from_string(smoothing);
  o.smoothing.window = smoothing_window;
  o.point_quantile = point_quantile;
  o.calibration = calibration_kind_from_string(calibration);
  o.horizon_factor = horizon_factor;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  return o;
}

py::dict loo_dict(const LooReport& r) {
  py::list models;
  for (const auto& s : r.models)
    models.append(py::dict(py::arg("model") = s.model, py::arg("score") = s.score, py::arg("coverage") = s.coverage,
                           py::arg("criterion") = s.criterion));
  return py::dict(py::arg("models") = models, py::arg("chosen") = r.chosen, py::arg("weights") = r.weights);
}

}  // namespace

void bind_prognostics(py::module_& m) {
  py::class_<RulEstimator>(m, "RulEstimator", "RUL with an interval from a fleet of run-to-failure units")
      .def_static(
          "fit",
          [](const py::sequence& units, const std::vector<std::string>& feature_names, const std::string& indicator,
             const std::string& indicator_feature, const std::string& model, const std::vector<std::string>& candidates,
             double level, Index baseline_rows, double baseline_fraction, const std::string& smoothing,
             Index smoothing_window, double point_quantile, const std::string& calibration, double horizon_factor,
             Index samples, std::uint64_t seed, unsigned threads) {
            const Fleet fleet = fleet_from(units, feature_names);
            const auto o = make_options(indicator, indicator_feature, model, candidates, level, baseline_rows,
                                        baseline_fraction, smoothing, smoothing_window, point_quantile, calibration,
                                        horizon_factor, samples, seed, threads);
            py::gil_scoped_release release;
            return RulEstimator::fit(fleet, o);
          },
          py::arg("units"), py::arg("feature_names"), py::arg("indicator") = "fused", py::arg("indicator_feature") = "",
          py::arg("model") = "automatic", py::arg("candidates") = std::vector<std::string>{}, py::arg("level") = 0.9,
          py::arg("baseline_rows") = 0, py::arg("baseline_fraction") = 0.1, py::arg("smoothing") = "moving_median",
          py::arg("smoothing_window") = 9, py::arg("point_quantile") = 0.5, py::arg("calibration") = "none",
          py::arg("horizon_factor") = 2.0, py::arg("samples") = 2000, py::arg("seed") = default_seed,
          py::arg("threads") = 1)
      .def(
          "predict",
          [](const RulEstimator& e, const py::dict& unit, double level) {
            const auto u = unit_from(unit, 0);
            py::gil_scoped_release release;
            const auto p = e.predict(u, level);
            py::gil_scoped_acquire gil;
            return prediction_dict(p);
          },
          py::arg("unit"), py::arg("level") = 0.9)
      .def(
          "predict_all_times",
          [](const RulEstimator& e, const py::dict& unit, double level) {
            const auto u = unit_from(unit, 0);
            std::vector<RulPrediction> all;
            {
              py::gil_scoped_release release;
              all = e.predict_all_times(u, level);
            }
            py::list out;
            for (const auto& p : all) out.append(prediction_dict(p));
            return out;
          },
          py::arg("unit"), py::arg("level") = 0.9)
      .def("indicator", [](const RulEstimator& e, const py::dict& unit) { return e.indicator(unit_from(unit, 0)); },
           py::arg("unit"))
      .def_property_readonly("feature_names", &RulEstimator::feature_names)
      .def_property_readonly("model", [](const RulEstimator& e) { return std::string(to_string(e.model())); })
      .def_property_readonly("threshold", &RulEstimator::threshold)
      .def_property_readonly("selection_report", [](const RulEstimator& e) { return loo_dict(e.selection_report()); })
      .def("to_json", [](const RulEstimator& e) { return e.to_json().dump(); })
      .def_static("from_json", [](const py::handle& doc) { return RulEstimator::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<RulEstimator>());
  m.def("rmse", &rmse, py::arg("predicted"), py::arg("truth"));
  m.def("mae", &mae, py::arg("predicted"), py::arg("truth"));
  m.def("bias", &bias, py::arg("predicted"), py::arg("truth"));
  m.def("phm2012_accuracy", &phm2012_accuracy, py::arg("predicted_rul"), py::arg("actual_rul"));
  m.def("phm2012_score", &phm2012_score, py::arg("predicted"), py::arg("truth"));
  m.def("interval_coverage", &interval_coverage, py::arg("lower"), py::arg("upper"), py::arg("truth"));
}

}  // namespace phm::python
