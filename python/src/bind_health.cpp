// phm._core.health: paper §5 — the GMM-NLL indicator (Eq. 3), the Mahalanobis baseline, the
// references (Eq. 4, 6), the Normalized-RUL (Eq. 5) and the indicator quality metrics.
#include "common.hpp"

#include <phm/health.hpp>

namespace phm::python {
namespace {

using namespace phm::health;

py::dict summary_dict(const ModeSummary& s) {
  return py::dict(py::arg("mode") = s.mode, py::arg("count") = s.count, py::arg("median") = s.median,
                  py::arg("mean") = s.mean, py::arg("std") = s.std, py::arg("q05") = s.q05, py::arg("q95") = s.q95,
                  py::arg("normalized_rul") = s.normalized_rul, py::arg("median_window_rul") = s.median_window_rul,
                  py::arg("beyond_failure") = s.beyond_failure, py::arg("auc") = s.auc);
}

void bind_indicators(py::module_& m) {
  py::class_<GmmNllIndicator>(m, "GmmNllIndicator", "HI = -log p(x) under a GMM of the healthy windows (Eq. 3)")
      .def_static(
          "fit",
          [](const Eigen::Ref<const Matrix>& X, bool standardize, Index n_components, Index k_min, Index k_max,
             Index n_init, double reg_covar, std::uint64_t seed, unsigned threads) {
            GmmNllOptions o;
            o.standardize = standardize;
            o.n_components = n_components;
            o.select.k_min = k_min;
            o.select.k_max = k_max;
            o.select.fit.n_init = n_init;
            o.select.fit.reg_covar = reg_covar;
            o.select.fit.seed = seed;
            o.select.fit.threads = threads;
            py::gil_scoped_release release;
            return GmmNllIndicator::fit(X, o);
          },
          py::arg("X_healthy"), py::arg("standardize") = true, py::arg("n_components") = 0, py::arg("k_min") = 1,
          py::arg("k_max") = 8, py::arg("n_init") = 5, py::arg("reg_covar") = 1e-6, py::arg("seed") = default_seed,
          py::arg("threads") = 0)
      .def(py::init<gmm::GaussianMixture, std::optional<features::Standardizer>>(), py::arg("model"),
           py::arg("standardizer") = py::none())
      .def("evaluate", py::overload_cast<const Eigen::Ref<const Matrix>&, unsigned>(&GmmNllIndicator::evaluate, py::const_),
           py::arg("X"), py::arg("threads") = 1, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("model", &GmmNllIndicator::model)
      .def_property_readonly("standardizer", [](const GmmNllIndicator& g) { return g.standardizer(); })
      .def_property_readonly("n_features", &GmmNllIndicator::n_features)
      .def_property_readonly("bic", [](const GmmNllIndicator& g) {
        py::list out;
        if (g.selection())
          for (const auto& c : g.selection()->candidates)
            out.append(py::make_tuple(c.n_components, c.ok ? c.bic : std::numeric_limits<double>::quiet_NaN()));
        return out;
      }, "[(K, BIC)] of the selection (empty when K was fixed or loaded)")
      .def("to_json", [](const GmmNllIndicator& g) { return g.to_json().dump(); })
      .def_static("from_json", [](const py::handle& doc) { return GmmNllIndicator::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<GmmNllIndicator>());

  py::class_<MahalanobisIndicator>(m, "MahalanobisIndicator", "HI = D^2 under one Gaussian of the healthy windows (§4)")
      .def_static(
          "fit",
          [](const Eigen::Ref<const Matrix>& X, bool standardize, int ddof, double reg_covar) {
            return MahalanobisIndicator::fit(X, {.standardize = standardize, .ddof = ddof, .reg_covar = reg_covar});
          },
          py::arg("X_healthy"), py::arg("standardize") = true, py::arg("ddof") = 0, py::arg("reg_covar") = 1e-6)
      .def("evaluate", &MahalanobisIndicator::evaluate, py::arg("X"))
      .def("chi2_threshold", &MahalanobisIndicator::chi2_threshold, py::arg("p") = 0.95)
      .def_property_readonly("mean", &MahalanobisIndicator::mean)
      .def_property_readonly("covariance", &MahalanobisIndicator::covariance)
      .def_property_readonly("standardizer", [](const MahalanobisIndicator& g) { return g.standardizer(); })
      .def_property_readonly("n_features", &MahalanobisIndicator::n_features)
      .def("to_json", [](const MahalanobisIndicator& g) { return g.to_json().dump(); })
      .def_static("from_json",
                  [](const py::handle& doc) { return MahalanobisIndicator::from_json(json_argument(doc, "doc")); })
      .def(json_pickle<MahalanobisIndicator>());
}

void bind_references(py::module_& m) {
  py::class_<HealthReference>(m, "HealthReference", "HI_H, sigma_H, HI_F = HI_H + k sigma_H (Eq. 6)")
      .def(py::init([](double hi_h, double sigma_h, double k) {
             PHM_CHECK(std::isfinite(hi_h) && std::isfinite(sigma_h) && sigma_h > 0 && std::isfinite(k) && k > 0,
                       "phm.health.HealthReference", "hi_h must be finite and sigma_h, k positive, got ", hi_h, ", ",
                       sigma_h, ", ", k);
             return HealthReference{.hi_h = hi_h, .sigma_h = sigma_h, .k = k, .hi_f = hi_h + k * sigma_h};
           }),
           py::arg("hi_h"), py::arg("sigma_h"), py::arg("k") = 7.0)
      .def_static("from_healthy", &HealthReference::from_healthy, py::arg("hi_healthy"), py::arg("k") = 7.0,
                  py::arg("ddof") = 0)
      .def_readonly("hi_h", &HealthReference::hi_h)
      .def_readonly("sigma_h", &HealthReference::sigma_h)
      .def_readonly("k", &HealthReference::k)
      .def_readonly("hi_f", &HealthReference::hi_f)
      .def(py::pickle([](const HealthReference& r) { return py::make_tuple(r.hi_h, r.sigma_h, r.k, r.hi_f); },
                      [](const py::tuple& t) {
                        return HealthReference{.hi_h = t[0].cast<double>(), .sigma_h = t[1].cast<double>(),
                                               .k = t[2].cast<double>(), .hi_f = t[3].cast<double>()};
                      }))
      .def("normalized_rul", py::overload_cast<double>(&HealthReference::normalized_rul, py::const_), py::arg("hi"))
      .def("normalized_rul", py::overload_cast<const Eigen::Ref<const Vector>&>(&HealthReference::normalized_rul, py::const_),
           py::arg("hi"), "clip(1 - (HI - HI_H)/(HI_F - HI_H), 0, 1) per value (Eq. 5)");
  m.def("median", &median, py::arg("values"));
  m.def("quantile", &quantile, py::arg("values"), py::arg("p"));
  m.def("mode_medians", &mode_medians, py::arg("hi"), py::arg("modes"), "{mode: median HI} (Eq. 4)");
  m.def(
      "mode_table",
      [](const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes, const HealthReference& reference,
         const std::vector<int>& healthy_modes) {
        py::list out;
        for (const auto& s : mode_table(hi, modes, reference, healthy_modes)) out.append(summary_dict(s));
        return out;
      },
      py::arg("hi"), py::arg("modes"), py::arg("reference"), py::arg("healthy_modes"));
  m.def("monotonicity", &monotonicity, py::arg("sequences"));
  m.def("trendability", &trendability, py::arg("sequences"));
  m.def("prognosability", &prognosability, py::arg("sequences"));
  m.def("rank_auc", &phm::rank_auc, py::arg("positives"), py::arg("negatives"));
  m.def(
      "quality_metrics",
      [](const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes, const std::vector<int>& order,
         const std::vector<int>& healthy_modes) {
        const auto q = quality_metrics(hi, modes, order, healthy_modes);
        return py::dict(py::arg("monotonicity") = q.monotonicity, py::arg("trendability") = q.trendability,
                        py::arg("prognosability") = q.prognosability,
                        py::arg("median_monotonicity") = q.median_monotonicity, py::arg("mean_auc") = q.mean_auc,
                        py::arg("min_auc") = q.min_auc);
      },
      py::arg("hi"), py::arg("modes"), py::arg("order"), py::arg("healthy_modes"));
}

}  // namespace

void bind_health(py::module_& m) {
  bind_indicators(m);
  bind_references(m);
}

}  // namespace phm::python
