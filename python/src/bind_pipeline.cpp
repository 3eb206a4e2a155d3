// phm._core.pipeline: the paper end to end (§3 -> §6) from one configuration ("phm.pipeline",
// docs/reproduce.md), every intermediate result returned as NumPy arrays, dicts and the fitted
// model objects of the other submodules.
#include "common.hpp"

#include <phm/pipeline.hpp>

namespace phm::python {
namespace {

using namespace phm::pipeline;

py::dict mode_dict(const Results& results, ModeResult&& m) {
  py::dict d;
  d["name"] = m.name;
  d["healthy"] = m.healthy;
  d["t"] = std::move(m.t);
  d["alpha"] = std::move(m.alpha);
  if (m.integration) {
    d["integration_status"] = std::string(dynamics::to_string(m.integration->status));
  } else {
    d["integration_status"] = py::none();
  }
  d["features"] = std::move(m.features.values);
  d["window_start"] = m.features.starts;
  d["pca_scores"] = std::move(m.pca_scores);
  py::dict indicators;
  for (std::size_t i = 0; i < m.indicators.size(); ++i) {
    auto& track = m.indicators[i];
    indicators[py::str(results.indicators[i].tag)] =
        py::dict(py::arg("hi") = std::move(track.hi), py::arg("rul") = std::move(track.rul),
                 py::arg("median_hi") = track.median_hi, py::arg("mode_rul") = track.mode_rul);
  }
  d["indicators"] = indicators;
  d["mahalanobis_exceedance"] = m.mahalanobis_exceedance;
  d["frames"] = std::move(m.frames);
  d["sequence_start"] = std::move(m.sequence_start);
  d["sequence_target"] = std::move(m.sequence_target);
  d["sequence_prediction"] = std::move(m.sequence_prediction);
  d["sequence_split"] = m.sequence_split;
  d["median_prediction"] = m.median_prediction;
  d["median_test_prediction"] = m.median_test_prediction;
  return d;
}

py::list indicator_list(const Results& results) {
  py::list out;
  for (const auto& fi : results.indicators) {
    const auto& q = fi.quality;
    out.append(py::dict(
        py::arg("tag") = fi.tag, py::arg("label") = fi.label, py::arg("name") = std::string(fi.model->name()),
        py::arg("reference") = fi.reference, py::arg("model_json") = fi.model->to_json().dump(),
        py::arg("quality") = py::dict(py::arg("monotonicity") = q.monotonicity, py::arg("trendability") = q.trendability,
                                      py::arg("prognosability") = q.prognosability,
                                      py::arg("median_monotonicity") = q.median_monotonicity,
                                      py::arg("mean_auc") = q.mean_auc, py::arg("min_auc") = q.min_auc)));
  }
  return out;
}

py::dict training_dict(const Results& r) {
  py::list history;
  for (const auto& e : r.history)
    history.append(py::dict(py::arg("epoch") = e.epoch, py::arg("train_loss") = e.train_loss,
                            py::arg("validation_loss") = e.validation_loss, py::arg("improved") = e.improved));
  py::object model = py::none();
  if (const auto* f = std::get_if<lstm::Model<float>>(&r.lstm)) model = py::cast(*f);
  if (const auto* d = std::get_if<lstm::Model<double>>(&r.lstm)) model = py::cast(*d);
  return py::dict(py::arg("trained") = r.lstm_trained, py::arg("history") = history,
                  py::arg("best_epoch") = r.training.best_epoch,
                  py::arg("best_validation_loss") = r.training.best_validation_loss, py::arg("model") = model,
                  py::arg("test_rmse") = r.test_rmse, py::arg("test_mae") = r.test_mae,
                  py::arg("train_sequences") = r.train_sequences,
                  py::arg("validation_sequences") = r.validation_sequences, py::arg("test_sequences") = r.test_sequences);
}

py::dict results_dict(Results&& r) {
  py::dict d;
  d["config"] = from_json(config_to_json(r.config));
  d["feature_names"] = r.feature_names;
  py::list modes;
  for (auto& m : r.modes) modes.append(mode_dict(r, std::move(m)));
  d["modes"] = modes;
  d["scaler"] = r.scaler;
  d["pca"] = r.pca;
  d["mahalanobis"] = r.mahalanobis;
  d["mahalanobis_threshold"] = r.mahalanobis_threshold;
  d["mahalanobis_false_alarm"] = r.mahalanobis_false_alarm;
  d["mahalanobis_false_alarm_in_sample"] = r.mahalanobis_false_alarm_in_sample;
  py::list bic;
  for (const auto& c : r.selection.candidates)
    bic.append(py::dict(py::arg("n_components") = c.n_components, py::arg("ok") = c.ok, py::arg("bic") = c.bic,
                        py::arg("aic") = c.aic, py::arg("lower_bound") = c.lower_bound));
  d["selection"] = bic;
  d["gmm"] = r.gmm;
  d["indicators"] = indicator_list(r);
  d["frequencies"] = r.frequencies;
  d["lstm"] = training_dict(r);
  d["times"] = py::dict(py::arg("simulate") = r.times.simulate, py::arg("features") = r.times.features,
                        py::arg("gmm_health") = r.times.gmm_health, py::arg("cwt") = r.times.cwt,
                        py::arg("lstm") = r.times.lstm, py::arg("total") = r.times.total);
  return d;
}

/// A "phm.pipeline" document from a dict or JSON text; a dict without "format" is taken as one
/// (so that run({"lstm": {"hidden": 8}}) works) — a document with another format is refused.
Config config_argument(const py::object& config) {
  if (config.is_none()) return paper_config();
  nlohmann::json doc = json_argument(config, "config");
  if (doc.is_object() && !doc.contains("format")) {
    doc["format"] = "phm.pipeline";
    doc["version"] = 1;
  }
  return config_from_json(doc);
}

}  // namespace

void bind_pipeline(py::module_& m) {
  m.def("paper_config", [] { return from_json(config_to_json(paper_config())); },
        "the reference configuration, every key (docs/reference_scenario.md)");
  m.def("normalize_config", [](const py::object& config) { return from_json(config_to_json(config_argument(config))); },
        "a (partial) configuration checked and completed with the defaults", py::arg("config"));
  m.def(
      "run",
      [](const py::object& config, const std::optional<py::function>& progress) {
        const Config c = config_argument(config);
        ProgressCallback callback;
        if (progress)
          callback = [&progress](std::string_view stage, std::size_t done, std::size_t total) {
            py::gil_scoped_acquire gil;
            (*progress)(std::string(stage), done, total);
          };
        Results r;
        {
          py::gil_scoped_release release;
          r = run(c, callback);
        }
        return results_dict(std::move(r));
      },
      "run every stage of the paper; progress(stage, done, total) is called from the calling thread",
      py::arg("config") = py::none(), py::arg("progress") = py::none());
}

}  // namespace phm::python
