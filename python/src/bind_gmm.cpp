// phm._core.gmm: the mixture (Eq. 2 of the paper), EM fits and BIC selection. The scikit-learn
// estimator around it is python/phm/gmm.py.
#include "common.hpp"

#include <phm/gmm.hpp>

namespace phm::python {
namespace {

using gmm::GaussianMixture;

py::dict fit_result_dict(gmm::FitResult&& r) {
  py::dict d;
  d["status"] = std::string(gmm::to_string(r.status));
  d["converged"] = r.converged();
  d["n_iter"] = r.n_iter;
  d["lower_bound"] = r.lower_bound;
  d["history"] = r.history;
  d["best_run"] = r.best_run;
  d["collapsed_component"] = r.collapsed_component;
  d["reseeded_components"] = r.reseeded_components;
  py::list runs;
  for (const auto& run : r.runs)
    runs.append(py::dict(py::arg("lower_bound") = run.lower_bound, py::arg("n_iter") = run.n_iter,
                         py::arg("status") = std::string(gmm::to_string(run.status))));
  d["runs"] = runs;
  d["model"] = std::move(r.model);
  return d;
}

gmm::FitOptions fit_options(Index n_components, const std::string& covariance_type, double tol, double reg_covar,
                            Index max_iter, Index n_init, const std::string& init, std::uint64_t seed,
                            unsigned threads, const std::string& on_collapse,
                            const std::optional<GaussianMixture>& initial) {
  gmm::FitOptions o;
  o.n_components = n_components;
  o.covariance_type = gmm::parse_covariance_type(covariance_type);
  o.tol = tol;
  o.reg_covar = reg_covar;
  o.max_iter = max_iter;
  o.n_init = n_init;
  o.init = gmm::parse_init_method(init);
  o.seed = seed;
  o.threads = threads;
  PHM_CHECK(on_collapse == "stop" || on_collapse == "reseed", "phm.gmm.fit", "on_collapse must be \"stop\" or ",
            "\"reseed\", got \"", on_collapse, "\"");
  o.on_collapse = on_collapse == "stop" ? gmm::CollapsePolicy::stop : gmm::CollapsePolicy::reseed;
  o.initial = initial;
  return o;
}

void bind_mixture(py::module_& m) {
  py::class_<GaussianMixture>(m, "GaussianMixture",
                              "Fitted or given mixture p(x) = sum_k pi_k N(x; mu_k, Sigma_k) (Eq. 2); covariances "
                              "in the library's layout (list of matrices, see docs/gmm.md)")
      .def(py::init([](const std::string& type, Vector weights, Matrix means, std::vector<Matrix> covariances) {
             return GaussianMixture(gmm::parse_covariance_type(type), std::move(weights), std::move(means),
                                    std::move(covariances));
           }),
           py::arg("covariance_type"), py::arg("weights"), py::arg("means"), py::arg("covariances"))
      .def_static(
          "from_precisions",
          [](const std::string& type, Vector weights, Matrix means, const std::vector<Matrix>& precisions) {
            return GaussianMixture::from_precisions(gmm::parse_covariance_type(type), std::move(weights),
                                                    std::move(means), precisions);
          },
          py::arg("covariance_type"), py::arg("weights"), py::arg("means"), py::arg("precisions"))
      .def_property_readonly("covariance_type",
                             [](const GaussianMixture& g) { return std::string(gmm::to_string(g.covariance_type())); })
      .def_property_readonly("n_components", &GaussianMixture::n_components)
      .def_property_readonly("n_features", &GaussianMixture::n_features)
      .def_property_readonly("n_parameters", &GaussianMixture::n_parameters)
      .def_property_readonly("weights", &GaussianMixture::weights)
      .def_property_readonly("means", &GaussianMixture::means)
      .def_property_readonly("covariances", &GaussianMixture::covariances)
      .def_property_readonly("precisions", &GaussianMixture::precisions)
      .def_property_readonly("precisions_cholesky", &GaussianMixture::precisions_cholesky)
      .def("score_samples", &GaussianMixture::score_samples, py::arg("X"), py::arg("threads") = 1,
           py::call_guard<py::gil_scoped_release>())
      .def("score", &GaussianMixture::score, py::arg("X"), py::arg("threads") = 1,
           py::call_guard<py::gil_scoped_release>())
      .def("weighted_log_prob", &GaussianMixture::weighted_log_prob, py::arg("X"),
           py::call_guard<py::gil_scoped_release>())
      .def("predict_proba", &GaussianMixture::predict_proba, py::arg("X"), py::call_guard<py::gil_scoped_release>())
      .def("predict", &GaussianMixture::predict, py::arg("X"), py::call_guard<py::gil_scoped_release>())
      .def("mahalanobis_squared", &GaussianMixture::mahalanobis_squared, py::arg("X"),
           py::call_guard<py::gil_scoped_release>())
      .def(
          "sample",
          [](const GaussianMixture& g, Index n, std::uint64_t seed) {
            auto s = g.sample(n, seed);
            return py::make_tuple(std::move(s.X), std::move(s.labels));
          },
          py::arg("n"), py::arg("seed") = default_seed)
      .def("bic", &GaussianMixture::bic, py::arg("X"))
      .def("aic", &GaussianMixture::aic, py::arg("X"))
      .def("to_json", [](const GaussianMixture& g) { return g.to_json().dump(); })
      .def_static("from_json", [](const py::handle& doc) { return GaussianMixture::from_json(json_argument(doc, "doc")); })
      .def("__eq__", [](const GaussianMixture& a, const GaussianMixture& b) { return a == b; })
      .def(json_pickle<GaussianMixture>());
}

}  // namespace

void bind_gmm(py::module_& m) {
  bind_mixture(m);
  m.def("n_parameters", [](const std::string& type, Index k, Index d) {
    return gmm::n_parameters(gmm::parse_covariance_type(type), k, d);
  });
  m.def(
      "fit",
      [](const Eigen::Ref<const Matrix>& X, Index n_components, const std::string& covariance_type, double tol,
         double reg_covar, Index max_iter, Index n_init, const std::string& init, std::uint64_t seed,
         unsigned threads, const std::string& on_collapse, const std::optional<GaussianMixture>& initial,
         const std::optional<Vector>& sample_weight) {
        const auto options = fit_options(n_components, covariance_type, tol, reg_covar, max_iter, n_init, init, seed,
                                         threads, on_collapse, initial);
        gmm::FitResult r;
        {
          py::gil_scoped_release release;
          r = sample_weight ? gmm::fit(X, *sample_weight, options) : gmm::fit(X, options);
        }
        return fit_result_dict(std::move(r));
      },
      "EM fit (Dempster, Laird & Rubin 1977) with scikit-learn 1.2's iteration semantics; returns a dict",
      py::arg("X"), py::arg("n_components") = 1, py::arg("covariance_type") = "full", py::arg("tol") = 1e-3,
      py::arg("reg_covar") = 1e-6, py::arg("max_iter") = 100, py::arg("n_init") = 5, py::arg("init") = "kmeans",
      py::arg("seed") = default_seed, py::arg("threads") = 0, py::arg("on_collapse") = "stop",
      py::arg("initial") = py::none(), py::arg("sample_weight") = py::none());
  m.def(
      "fit_warm",
      [](const Eigen::Ref<const Matrix>& X, const GaussianMixture& model, double tol, double reg_covar,
         Index max_iter, unsigned threads) {
        gmm::FitOptions o;
        o.n_components = model.n_components();
        o.covariance_type = model.covariance_type();
        o.tol = tol;
        o.reg_covar = reg_covar;
        o.max_iter = max_iter;
        o.threads = threads;
        gmm::FitResult r;
        {
          py::gil_scoped_release release;
          r = gmm::fit_warm(X, model, o);
        }
        return fit_result_dict(std::move(r));
      },
      "continue EM from `model` (scikit-learn warm_start=True)", py::arg("X"), py::arg("model"),
      py::arg("tol") = 1e-3, py::arg("reg_covar") = 1e-6, py::arg("max_iter") = 100, py::arg("threads") = 0);
  m.def(
      "estimate_parameters",
      [](const Eigen::Ref<const Matrix>& X, const Eigen::Ref<const Matrix>& responsibilities,
         const std::string& type, double reg_covar) {
        const Vector w = Vector::Ones(X.rows());
        return gmm::estimate_parameters(X, w, responsibilities, gmm::parse_covariance_type(type), reg_covar);
      },
      py::arg("X"), py::arg("responsibilities"), py::arg("covariance_type") = "full", py::arg("reg_covar") = 1e-6);
  m.def(
      "select",
      [](const Eigen::Ref<const Matrix>& X, Index k_min, Index k_max, const std::vector<std::string>& types,
         const std::string& criterion, Index n_init, double reg_covar, std::uint64_t seed, unsigned threads) {
        gmm::SelectOptions o;
        o.k_min = k_min;
        o.k_max = k_max;
        o.covariance_types.clear();
        for (const auto& t : types) o.covariance_types.push_back(gmm::parse_covariance_type(t));
        PHM_CHECK(criterion == "bic" || criterion == "aic", "phm.gmm.select", "criterion must be \"bic\" or \"aic\", got \"",
                  criterion, "\"");
        o.criterion = criterion == "bic" ? gmm::Criterion::bic : gmm::Criterion::aic;
        o.fit.n_init = n_init;
        o.fit.reg_covar = reg_covar;
        o.fit.seed = seed;
        o.fit.threads = threads;
        gmm::SelectionResult r;
        {
          py::gil_scoped_release release;
          r = gmm::select(X, o);
        }
        py::list candidates;
        for (const auto& c : r.candidates)
          candidates.append(py::dict(
              py::arg("n_components") = c.n_components,
              py::arg("covariance_type") = std::string(gmm::to_string(c.covariance_type)), py::arg("ok") = c.ok,
              py::arg("bic") = c.bic, py::arg("aic") = c.aic, py::arg("lower_bound") = c.lower_bound,
              py::arg("n_iter") = c.n_iter, py::arg("status") = std::string(gmm::to_string(c.status)),
              py::arg("error") = c.error));
        py::dict d;
        d["candidates"] = candidates;
        d["best"] = r.best;
        d["best_fit"] = fit_result_dict(std::move(r.best_fit));
        return d;
      },
      "BIC/AIC selection over K and covariance types (reference scenario: K = 1..8, full)", py::arg("X"),
      py::arg("k_min") = 1, py::arg("k_max") = 8, py::arg("covariance_types") = std::vector<std::string>{"full"},
      py::arg("criterion") = "bic", py::arg("n_init") = 5, py::arg("reg_covar") = 1e-6,
      py::arg("seed") = default_seed, py::arg("threads") = 0);
}

}  // namespace phm::python
