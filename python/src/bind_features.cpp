// phm._core.features: paper §4 — windowed features (with their names), Standardizer, PCA and
// the one-Gaussian Mahalanobis baseline with its χ² threshold.
#include "common.hpp"

#include <phm/features.hpp>

namespace phm::python {
namespace {

using namespace phm::features;

Remainder parse_remainder(const std::string& name) {
  if (name == "drop") return Remainder::drop;
  if (name == "keep") return Remainder::keep;
  if (name == "reject") return Remainder::reject;
  throw phm::invalid_argument("phm.features: remainder must be \"drop\", \"keep\" or \"reject\", got \"" + name + "\"");
}

ThresholdRule parse_rule(const std::string& name) {
  if (name == "chi_square") return ThresholdRule::chi_square;
  if (name == "hotelling_new") return ThresholdRule::hotelling_new;
  if (name == "hotelling_fitted") return ThresholdRule::hotelling_fitted;
  throw phm::invalid_argument("phm.features: rule must be \"chi_square\", \"hotelling_new\" or \"hotelling_fitted\", got \"" +
                              name + "\"");
}

void bind_extract(py::module_& m) {
  py::class_<FeatureMatrix>(m, "FeatureMatrix", "N windows x D features with their names (paper §4)")
      .def_readonly("values", &FeatureMatrix::values)
      .def_readonly("names", &FeatureMatrix::names)
      .def_readonly("starts", &FeatureMatrix::starts)
      .def_readonly("lengths", &FeatureMatrix::lengths)
      .def("column", &FeatureMatrix::column, py::arg("name"))
      .def("__len__", &FeatureMatrix::rows);
  m.def(
      "extract",
      [](const Eigen::Ref<const Vector>& signal, Index length, Index hop, Index offset, const std::string& remainder,
         bool shape_statistics, bool spectral, double sampling_rate, std::optional<std::vector<double>> band_edges) {
        const WindowOptions windows{.length = length, .hop = hop, .offset = offset, .remainder = parse_remainder(remainder)};
        FeatureSet set;
        set.shape_statistics = shape_statistics;
        set.spectral = spectral;
        set.sampling_rate = sampling_rate;
        if (band_edges) set.band_edges = *band_edges;
        py::gil_scoped_release release;
        return extract(signal, windows, set);
      },
      "time-domain features of every window (paper §4; opt-in shape and spectral features)", py::arg("signal"),
      py::arg("length") = 100, py::arg("hop") = 100, py::arg("offset") = 0, py::arg("remainder") = "drop",
      py::arg("shape_statistics") = false, py::arg("spectral") = false, py::arg("sampling_rate") = 1000.0,
      py::arg("band_edges") = py::none());
  m.def("paper_feature_names", &paper_feature_names);
}

void bind_standardizer(py::module_& m) {
  py::class_<Standardizer>(m, "Standardizer", "z = (x - mean) / scale, population statistics (sklearn StandardScaler)")
      .def(py::init<Vector, Vector>(), py::arg("mean"), py::arg("scale"))
      .def_static("fit", &Standardizer::fit, py::arg("X"))
      .def_property_readonly("mean", &Standardizer::mean)
      .def_property_readonly("scale", &Standardizer::scale)
      .def_property_readonly("fitted", &Standardizer::fitted)
      .def("transform", &Standardizer::transform, py::arg("X"))
      .def("inverse_transform", &Standardizer::inverse_transform, py::arg("Z"))
      .def("to_json", [](const Standardizer& s) { return s.to_json().dump(); })
      .def_static("from_json", [](const py::handle& doc) { return Standardizer::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<Standardizer>());
}

void bind_pca(py::module_& m) {
  py::class_<Pca>(m, "Pca", "PCA by thin SVD of the centred data (scikit-learn's PCA attributes)")
      .def_static(
          "fit",
          [](const Eigen::Ref<const Matrix>& X, Index n_components, const std::string& sign_rule) {
            PHM_CHECK(sign_rule == "largest_loading_positive" || sign_rule == "largest_score_positive", "phm.features.Pca.fit",
                      "sign_rule must be \"largest_loading_positive\" or \"largest_score_positive\", got \"", sign_rule, "\"");
            const PcaOptions o{.components = n_components,
                               .sign_rule = sign_rule == "largest_loading_positive" ? SignRule::largest_loading_positive
                                                                                    : SignRule::largest_score_positive};
            return Pca::fit(X, o);
          },
          py::arg("X"), py::arg("n_components") = 0, py::arg("sign_rule") = "largest_loading_positive")
      .def_property_readonly("mean", &Pca::mean)
      .def_property_readonly("components", &Pca::components)
      .def_property_readonly("singular_values", &Pca::singular_values)
      .def_property_readonly("explained_variance", &Pca::explained_variance)
      .def_property_readonly("explained_variance_ratio", &Pca::explained_variance_ratio)
      .def_property_readonly("n_samples", &Pca::n_samples)
      .def("transform", &Pca::transform, py::arg("X"))
      .def("inverse_transform", &Pca::inverse_transform, py::arg("Z"))
      .def("to_json", [](const Pca& p) { return p.to_json().dump(); })
      .def_static("from_json", [](const py::handle& doc) { return Pca::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<Pca>());
}

void bind_mahalanobis(py::module_& m) {
  py::class_<MahalanobisModel>(m, "MahalanobisModel", "one Gaussian N(mu, Sigma): D^2 and its chi^2 threshold (paper §4)")
      .def(py::init<Vector, Matrix>(), py::arg("mean"), py::arg("covariance"))
      .def_static(
          "fit",
          [](const Eigen::Ref<const Matrix>& X, double regularization, bool unbiased) {
            return MahalanobisModel::fit(X, {.regularization = regularization,
                                             .estimator = unbiased ? CovarianceEstimator::unbiased
                                                                   : CovarianceEstimator::maximum_likelihood});
          },
          py::arg("X"), py::arg("regularization") = 1e-6, py::arg("unbiased") = false)
      .def_property_readonly("mean", &MahalanobisModel::mean)
      .def_property_readonly("covariance", &MahalanobisModel::covariance)
      .def_property_readonly("n_samples", &MahalanobisModel::n_samples)
      .def_property_readonly("log_determinant", &MahalanobisModel::log_determinant)
      .def("squared_distance", &MahalanobisModel::squared_distance, py::arg("X"))
      .def("negative_log_likelihood", &MahalanobisModel::negative_log_likelihood, py::arg("X"))
      .def(
          "threshold",
          [](const MahalanobisModel& mm, double level, const std::string& rule) { return mm.threshold(level, parse_rule(rule)); },
          py::arg("level") = 0.95, py::arg("rule") = "chi_square")
      .def("ellipse", &MahalanobisModel::ellipse, py::arg("level") = 0.95, py::arg("n_points") = 101, py::arg("i") = 0,
           py::arg("j") = 1)
      .def("to_json", [](const MahalanobisModel& mm) { return mm.to_json().dump(); })
      .def_static("from_json",
                  [](const py::handle& doc) { return MahalanobisModel::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<MahalanobisModel>());
  m.def("false_alarm_rate", &false_alarm_rate, py::arg("model"), py::arg("healthy"), py::arg("level") = 0.95);
  m.def("chi_square_quantile", &chi_square_quantile, py::arg("p"), py::arg("dof"));
}

}  // namespace

void bind_features(py::module_& m) {
  bind_extract(m);
  bind_standardizer(m);
  bind_pca(m);
  bind_mahalanobis(m);
}

}  // namespace phm::python
