// Tests of phm::gmm: scikit-learn 1.2.1 reference values, closed forms and EM invariants.
#include <catch2/catch.hpp>

#include <phm/gmm.hpp>
#include <phm/io.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::gmm;

namespace {

const nlohmann::json& reference() {
  static const nlohmann::json doc = phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/gmm/reference.json");
  return doc;
}

const Matrix& reference_data() {
  static const Matrix X = phm::io::read_csv(std::string(PHM_TEST_DATA_DIR) + "/gmm/data.csv").matrix({"x0", "x1", "x2"});
  return X;
}

double rel_err(const Matrix& a, const Matrix& b) { return (a - b).norm() / std::max(b.norm(), 1e-300); }

Matrix covariance_stack(const GaussianMixture& m) {  // every layout flattened into one matrix
  Matrix out(0, 0);
  for (const Matrix& c : m.covariances()) {
    Matrix grown(out.rows() + c.rows(), std::max(out.cols(), c.cols()));
    grown.setZero();
    grown.topLeftCorner(out.rows(), out.cols()) = out;
    grown.bottomLeftCorner(c.rows(), c.cols()) = c;
    out = grown;
  }
  return out;
}

/// Draws from K well-separated Gaussians in d dimensions (centres 8 apart along the axes).
GaussianMixture separated_truth(Index K, Index d) {
  Vector w = Vector::Constant(K, 1.0 / static_cast<double>(K));
  Matrix means = Matrix::Zero(K, d);
  std::vector<Matrix> cov;
  for (Index k = 0; k < K; ++k) {
    means(k, k % d) = 8.0 * static_cast<double>(1 + k / d);
    Matrix C = Matrix::Identity(d, d) * (0.5 + 0.1 * static_cast<double>(k));
    C(0, d - 1) = C(d - 1, 0) = 0.1;
    cov.push_back(C);
  }
  return GaussianMixture(CovarianceType::full, w, means, cov);
}

}  // namespace

TEST_CASE("GaussianMixture: EM iterates equal scikit-learn's from the same start", "[gmm][reference]") {
  const Matrix& X = reference_data();
  for (const std::string type : {"full", "tied", "diag", "spherical"}) {
    const GaussianMixture start = GaussianMixture::from_json(reference()["start"][type]);
    for (const auto& it : reference()["iterates"][type]) {
      FitOptions o;
      o.n_components = 3;
      o.covariance_type = parse_covariance_type(type);
      o.init = InitMethod::user;
      o.initial = start;
      o.tol = 0.0;
      o.max_iter = it["max_iter"].get<Index>();
      const FitResult r = fit(X, o);
      nlohmann::json expect = it;
      expect["covariance_type"] = type;
      const GaussianMixture sk = GaussianMixture::from_json(expect);
      INFO(type << " max_iter " << o.max_iter);
      // Same arithmetic up to summation order: agreement to ~1e-14; 1e-10 leaves room for
      // the ill-conditioning of five iterations without hiding a formula difference (~1e-3).
      CHECK(r.n_iter == it["n_iter_"].get<Index>());
      CHECK(rel_err(r.model.weights(), sk.weights()) < 1e-10);
      CHECK(rel_err(r.model.means(), sk.means()) < 1e-10);
      CHECK(rel_err(covariance_stack(r.model), covariance_stack(sk)) < 1e-10);
      CHECK(std::abs(r.lower_bound - it["lower_bound_"].get<double>()) < 1e-12 * std::abs(r.lower_bound));
      CHECK(r.status == FitStatus::max_iter_reached);
    }
  }
}

TEST_CASE("GaussianMixture: a scikit-learn model loads and scores identically", "[gmm][reference]") {
  const Matrix& X = reference_data();
  for (const std::string type : {"full", "tied", "diag", "spherical"}) {
    INFO(type);
    const auto& ref = reference()["fitted"][type];
    const GaussianMixture m = GaussianMixture::from_json(ref["model"]);
    Vector expect_ll(X.rows());
    for (Index n = 0; n < X.rows(); ++n) expect_ll[n] = ref["score_samples"][static_cast<std::size_t>(n)].get<double>();
    // Both compute the same closed form from the same parameters; 1e-12 covers the rounding of
    // a Cholesky factorisation of a 3 x 3 matrix done by LAPACK there and Eigen here.
    CHECK(rel_err(m.score_samples(X), expect_ll) < 1e-12);
    Matrix proba(X.rows(), 3);
    for (Index n = 0; n < X.rows(); ++n)
      for (Index k = 0; k < 3; ++k) proba(n, k) = ref["predict_proba"][static_cast<std::size_t>(n)][static_cast<std::size_t>(k)].get<double>();
    CHECK((m.predict_proba(X) - proba).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(m.bic(X) == Approx(ref["bic"].get<double>()).epsilon(1e-12));
    CHECK(m.aic(X) == Approx(ref["aic"].get<double>()).epsilon(1e-12));
    CHECK(m.n_parameters() == ref["n_parameters"].get<Index>());
    // Loading from the precision factors alone gives the same densities (to rounding).
    nlohmann::json only_chol = ref["model"];
    only_chol.erase("covariances_");
    CHECK(rel_err(GaussianMixture::from_json(only_chol).score_samples(X), expect_ll) < 1e-12);
  }
}

TEST_CASE("n_parameters: scikit-learn's counts per covariance type", "[gmm][unit]") {
  // scikit-learn test_gaussian_mixture_n_parameters: K = 2, d = 5.
  CHECK(n_parameters(CovarianceType::spherical, 2, 5) == 13);
  CHECK(n_parameters(CovarianceType::diag, 2, 5) == 21);
  CHECK(n_parameters(CovarianceType::tied, 2, 5) == 26);
  CHECK(n_parameters(CovarianceType::full, 2, 5) == 41);
}

TEST_CASE("GaussianMixture: one-component NLL is ½D² + ½log|2πΣ| with the MLE covariance", "[gmm][unit]") {
  const Matrix& X = reference_data();
  FitOptions o;
  o.n_components = 1;
  o.reg_covar = 0.0;
  o.n_init = 1;
  const FitResult r = fit(X, o);
  // Naive independent estimate: sample mean, biased (1/N) covariance, explicit quadratic form.
  const Eigen::RowVectorXd mu = X.colwise().mean();
  const Matrix D = X.rowwise() - mu;
  const Matrix S = D.transpose() * D / static_cast<double>(X.rows());
  const Matrix Sinv = S.inverse();
  const double logdet = std::log((2.0 * std::numbers::pi * S).determinant());
  const Vector nll = -r.model.score_samples(X);
  for (Index n = 0; n < X.rows(); ++n) {
    const double d2 = D.row(n) * Sinv * D.row(n).transpose();
    // K = 1 converges in one M-step; the two evaluations differ by rounding only.
    CHECK(nll[n] == Approx(0.5 * d2 + 0.5 * logdet).epsilon(1e-12));
  }
  CHECK((r.model.mahalanobis_squared(X).col(0) - (D * Sinv).cwiseProduct(D).rowwise().sum()).cwiseAbs().maxCoeff() <
        1e-10);
}

TEST_CASE("fit: recovers a known mixture up to component order", "[gmm][property]") {
  const GaussianMixture truth = separated_truth(3, 4);
  const Sample s = truth.sample(6000, 7);
  FitOptions o;
  o.n_components = 3;
  const FitResult r = fit(s.X, o);
  CHECK(r.converged());
  for (Index k = 0; k < 3; ++k) {
    // Match each true component to the nearest fitted mean.
    Index j = 0;
    (r.model.means().rowwise() - truth.means().row(k)).rowwise().squaredNorm().minCoeff(&j);
    // Sampling error with ~2000 points per component: means ±0.05, covariances ±0.1, weights ±0.03.
    CHECK((r.model.means().row(j) - truth.means().row(k)).cwiseAbs().maxCoeff() < 0.08);
    CHECK((r.model.covariance(j) - truth.covariance(k)).cwiseAbs().maxCoeff() < 0.1);
    CHECK(std::abs(r.model.weights()[j] - truth.weights()[k]) < 0.03);
  }
}

TEST_CASE("fit: the log-likelihood never decreases during EM without regularisation", "[gmm][property]") {
  const Matrix& X = reference_data();
  for (const auto type : {CovarianceType::full, CovarianceType::tied, CovarianceType::diag, CovarianceType::spherical}) {
    FitOptions o;
    o.n_components = 3;
    o.covariance_type = type;
    o.reg_covar = 0.0;
    o.tol = 0.0;
    o.max_iter = 200;
    o.n_init = 1;
    o.init = InitMethod::random;
    const FitResult r = fit(X, o);
    INFO(to_string(type));
    REQUIRE(r.history.size() >= 2);
    for (std::size_t i = 1; i < r.history.size(); ++i)  // EM theorem; slack for rounding of the sums
      CHECK(r.history[i] >= r.history[i - 1] - 1e-12 * std::abs(r.history[i - 1]));
  }
}

TEST_CASE("select: BIC picks the true number of well-separated clusters", "[gmm][property]") {
  const Sample s = separated_truth(3, 3).sample(1500, 11);
  SelectOptions so;
  so.k_max = 6;
  so.fit.n_init = 2;
  const SelectionResult sel = select(s.X, so);
  REQUIRE(sel.candidates.size() == 6);
  CHECK(sel.candidates[sel.best].n_components == 3);
  CHECK(sel.best_fit.model.n_components() == 3);
  for (const Candidate& c : sel.candidates) CHECK(c.ok);
  // The BIC curve is the criterion of the returned models.
  CHECK(sel.candidates[sel.best].bic == Approx(sel.best_fit.model.bic(s.X)).epsilon(1e-14));
}

TEST_CASE("select: d = 1, K = 1 gives the same BIC for every covariance type", "[gmm][unit]") {
  Matrix X(50, 1);
  phm::Rng rng(3);
  for (Index n = 0; n < 50; ++n) X(n, 0) = phm::standard_normal(rng);
  SelectOptions so;
  so.k_max = 1;
  so.covariance_types = {CovarianceType::full, CovarianceType::tied, CovarianceType::diag, CovarianceType::spherical};
  const SelectionResult sel = select(X, so);
  for (const Candidate& c : sel.candidates) CHECK(c.bic == Approx(sel.candidates[0].bic).epsilon(1e-13));
}

TEST_CASE("fit: data near 1e6 with a small spread fit without loss of precision", "[gmm][property]") {
  // scikit-learn 1.2.1 fails here for tied/diag/spherical (E[x²] − μ² cancels to noise).
  const Index N = 400, d = 3;
  Matrix Z(N, d);
  phm::Rng rng(5);
  for (Index i = 0; i < Z.size(); ++i) Z.data()[i] = 1e-3 * phm::standard_normal(rng);
  const Matrix X = Z.array() + 1e6;
  // Reference: the covariance of the small part, which carries no offset at all.
  const Matrix Dz = Z.rowwise() - Z.colwise().mean();
  const Matrix Sz = Dz.transpose() * Dz / static_cast<double>(N);
  for (const auto type : {CovarianceType::full, CovarianceType::tied, CovarianceType::diag, CovarianceType::spherical}) {
    FitOptions o;
    o.n_components = 1;
    o.covariance_type = type;
    o.reg_covar = 0.0;
    o.n_init = 1;
    const FitResult r = fit(X, o);
    INFO(to_string(type));
    const Matrix C = r.model.covariance(0);
    Matrix expect = Sz;
    if (type == CovarianceType::diag) expect = Sz.diagonal().asDiagonal();
    if (type == CovarianceType::spherical) expect = Matrix::Identity(d, d) * Sz.trace() / static_cast<double>(d);
    // X itself is rounded to 1e6·2⁻⁵³ ≈ 1.2e-10 absolute, i.e. 1e-7 of the spread: the
    // covariance can be no better than ~2e-7 relative; cancellation would give O(1) errors.
    CHECK(rel_err(C, expect) < 1e-6);
    CHECK(std::isfinite(r.lower_bound));
  }
}

TEST_CASE("fit: integer sample weights equal duplicated rows", "[gmm][property]") {
  const Matrix& X = reference_data();
  Vector w(X.rows());
  Index total = 0;
  for (Index n = 0; n < X.rows(); ++n) total += static_cast<Index>(w[n] = static_cast<double>(n % 3));
  Matrix Xd(total, X.cols());
  Index row = 0;
  for (Index n = 0; n < X.rows(); ++n)
    for (Index c = 0; c < static_cast<Index>(w[n]); ++c) Xd.row(row++) = X.row(n);
  for (const auto type : {CovarianceType::full, CovarianceType::diag}) {
    FitOptions o;
    o.n_components = 3;
    o.covariance_type = type;
    o.init = InitMethod::user;
    o.initial = GaussianMixture::from_json(reference()["start"][std::string(to_string(type))]);
    o.tol = 0.0;
    o.max_iter = 10;
    const FitResult a = fit(X, w, o);
    const FitResult b = fit(Xd, o);
    // Same sums in a different order: rounding only.
    CHECK(rel_err(a.model.means(), b.model.means()) < 1e-12);
    CHECK(rel_err(covariance_stack(a.model), covariance_stack(b.model)) < 1e-12);
    CHECK(a.lower_bound == Approx(b.lower_bound).epsilon(1e-12));
  }
}

TEST_CASE("fit: degenerate data give a clear error without regularisation and fit with it", "[gmm][unit]") {
  // scikit-learn test_regularisation: 50 points on two locations, K = 25.
  Matrix X(50, 2);
  X.topRows(25).setOnes();
  X.bottomRows(25).setZero();
  FitOptions o;
  o.n_components = 25;
  o.reg_covar = 0.0;
  o.n_init = 1;
  CHECK_THROWS_AS(fit(X, o), phm::invalid_argument);
  CHECK_THROWS_WITH(fit(X, o), Catch::Contains("reg_covar") && Catch::Contains("component"));
  o.reg_covar = 1e-6;
  const FitResult r = fit(X, o);
  CHECK(std::isfinite(r.lower_bound));
  CHECK(r.model.score_samples(X).allFinite());
}

TEST_CASE("fit: a collapsing component is reported by index, or re-seeded", "[gmm][unit]") {
  // 60 points around the origin and one far outlier owned by component 1 with a tiny covariance.
  Matrix X(61, 2);
  phm::Rng rng(9);
  for (Index n = 0; n < 60; ++n) X.row(n) << phm::standard_normal(rng), phm::standard_normal(rng);
  X.row(60) << 50.0, 50.0;
  const GaussianMixture start(CovarianceType::full, (Vector(2) << 0.9, 0.1).finished(),
                              (Matrix(2, 2) << 0.0, 0.0, 50.0, 50.0).finished(),
                              {Matrix::Identity(2, 2), 1e-4 * Matrix::Identity(2, 2)});
  FitOptions o;
  o.n_components = 2;
  o.reg_covar = 0.0;
  o.init = InitMethod::user;
  o.initial = start;
  o.max_iter = 50;
  const FitResult stop = fit(X, o);
  CHECK(stop.status == FitStatus::collapsed);
  CHECK(stop.collapsed_component == 1);
  CHECK(stop.model.score_samples(X).allFinite());  // last valid parameters, never NaN
  o.on_collapse = CollapsePolicy::reseed;
  const FitResult re = fit(X, o);
  REQUIRE_FALSE(re.reseeded_components.empty());
  CHECK(re.reseeded_components.front() == 1);
  CHECK(re.model.score_samples(X).allFinite());
  CHECK(re.model.weights().allFinite());
}

TEST_CASE("GaussianMixture: JSON round trip is exact", "[gmm][unit]") {
  const Matrix& X = reference_data();
  for (const auto type : {CovarianceType::full, CovarianceType::tied, CovarianceType::diag, CovarianceType::spherical}) {
    FitOptions o;
    o.n_components = 3;
    o.covariance_type = type;
    o.n_init = 1;
    const GaussianMixture m = fit(X, o).model;
    const GaussianMixture back = GaussianMixture::from_json(nlohmann::json::parse(m.to_json().dump()));
    CHECK(back == m);
    CHECK((back.score_samples(X).array() == m.score_samples(X).array()).all());
  }
  CHECK_THROWS_AS(GaussianMixture::from_json(nlohmann::json::parse(R"({"format":"phm.gmm","version":1})")),
                  phm::invalid_argument);
  CHECK_THROWS_AS(GaussianMixture::from_json(nlohmann::json::parse(R"({"format":"phm.gmm","version":9})")),
                  phm::invalid_argument);
}

TEST_CASE("fit: same seed, same result for any thread count", "[gmm][property]") {
  const Sample s = separated_truth(3, 4).sample(60000, 13);  // large enough for the parallel E-step
  FitOptions o;
  o.n_components = 3;
  o.n_init = 2;
  o.max_iter = 6;
  o.threads = 1;
  const FitResult a = fit(s.X, o);
  o.threads = 2;
  const FitResult b = fit(s.X, o);
  o.threads = 3;
  const FitResult c = fit(s.X, o);
  CHECK(a.model == b.model);
  CHECK(a.model == c.model);
  CHECK(a.history == b.history);
  CHECK((a.model.score_samples(s.X, 1).array() == a.model.score_samples(s.X, 2).array()).all());
}

TEST_CASE("fit_warm: one plus one warm iterations equal two cold ones", "[gmm][unit]") {
  const Matrix& X = reference_data();
  FitOptions o;
  o.n_components = 3;
  o.init = InitMethod::user;
  o.initial = GaussianMixture::from_json(reference()["start"]["full"]);
  o.tol = 0.0;
  o.max_iter = 2;
  const FitResult two = fit(X, o);
  o.max_iter = 1;
  const FitResult one = fit(X, o);
  const FitResult warm = fit_warm(X, one.model, o);
  // The data are re-centred in each call: means round-trip through ±centre (1e-15).
  CHECK(rel_err(warm.model.means(), two.model.means()) < 1e-13);
  CHECK(rel_err(covariance_stack(warm.model), covariance_stack(two.model)) < 1e-13);
  CHECK(warm.lower_bound == Approx(two.lower_bound).epsilon(1e-13));
  CHECK(warm.lower_bound >= one.lower_bound);
}

TEST_CASE("fit: max_iter = 0 returns the initialisation; every init method gives a valid start", "[gmm][unit]") {
  const Matrix& X = reference_data();
  FitOptions o;
  o.n_components = 3;
  o.init = InitMethod::user;
  o.initial = GaussianMixture::from_json(reference()["start"]["full"]);
  o.max_iter = 0;
  const FitResult r = fit(X, o);
  CHECK(r.n_iter == 0);
  CHECK(rel_err(r.model.means(), o.initial->means()) < 1e-14);
  for (const auto init : {InitMethod::kmeans, InitMethod::kmeans_plus_plus, InitMethod::random, InitMethod::random_from_data}) {
    FitOptions p;
    p.n_components = 3;
    p.init = init;
    p.n_init = 2;
    const FitResult f = fit(X, p);
    INFO(to_string(init));
    CHECK(f.converged());
    CHECK(f.runs.size() == 2);
    // EM never lowers the bound: the final (best restart's) bound is the largest of its history, exactly.
    CHECK(f.lower_bound == *std::max_element(f.history.begin(), f.history.end()));
    // Means distinct and inside the data's bounding box (scikit-learn test_means_for_all_inits).
    for (Index k = 0; k < 3; ++k) {
      CHECK((f.model.means().row(k).array() >= X.colwise().minCoeff().array()).all());
      CHECK((f.model.means().row(k).array() <= X.colwise().maxCoeff().array()).all());
    }
  }
}

TEST_CASE("GaussianMixture: predict, predict_proba and sample agree with the parameters", "[gmm][unit]") {
  const GaussianMixture truth = separated_truth(2, 3);
  const Sample s = truth.sample(20000, 17);
  REQUIRE(s.X.rows() == 20000);
  const Matrix P = truth.predict_proba(s.X);
  CHECK((P.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-14);
  const auto labels = truth.predict(s.X);
  Index agree = 0;
  for (Index n = 0; n < s.X.rows(); ++n) {
    Index am = 0;
    P.row(n).maxCoeff(&am);
    CHECK(am == labels[static_cast<std::size_t>(n)]);
    agree += labels[static_cast<std::size_t>(n)] == s.labels[static_cast<std::size_t>(n)];
  }
  CHECK(agree > 19900);  // components 8 apart with variances < 1: almost no overlap
  for (Index k = 0; k < 2; ++k) {
    Matrix Xk(0, 3);
    std::vector<Index> rows;
    for (Index n = 0; n < s.X.rows(); ++n)
      if (s.labels[static_cast<std::size_t>(n)] == k) rows.push_back(n);
    Xk = s.X(rows, Eigen::all);
    const Eigen::RowVectorXd mu = Xk.colwise().mean();
    const Matrix D = Xk.rowwise() - mu;
    const Matrix C = D.transpose() * D / static_cast<double>(Xk.rows());
    // ~10000 draws: mean ±0.01·σ-ish, covariance ±0.03; bounds are about 4 standard errors.
    CHECK((mu - truth.means().row(k)).cwiseAbs().maxCoeff() < 0.04);
    CHECK((C - truth.covariance(k)).cwiseAbs().maxCoeff() < 0.05);
    CHECK_THAT(static_cast<double>(Xk.rows()) / 20000.0, IsClose(0.5, {.abs = 0.02}));
  }
  const Vector ll = truth.score_samples(s.X);
  CHECK(truth.score(s.X) == Approx(ll.mean()).epsilon(1e-15));
}

TEST_CASE("GaussianMixture: invalid input is rejected with a message", "[gmm][unit]") {
  const Matrix& X = reference_data();
  FitOptions o;
  o.n_components = 300;
  CHECK_THROWS_WITH(fit(X, o), Catch::Contains("n_components"));
  o.n_components = 2;
  Matrix bad = X;
  bad(3, 1) = std::nan("");
  CHECK_THROWS_WITH(fit(bad, o), Catch::Contains("non-finite"));
  CHECK_THROWS_AS(fit(Matrix(0, 3), o), phm::invalid_argument);
  CHECK_THROWS_WITH(fit(X, Vector::Ones(3), o), Catch::Contains("sample_weight"));
  const GaussianMixture m = GaussianMixture::from_json(reference()["start"]["full"]);
  CHECK_THROWS_WITH(m.score_samples(Matrix::Zero(4, 2)), Catch::Contains("columns"));
  CHECK_THROWS_AS(GaussianMixture(CovarianceType::full, Vector::Ones(1), Matrix::Zero(1, 2), {-Matrix::Identity(2, 2)}),
                  phm::invalid_argument);
  CHECK_THROWS_AS(parse_covariance_type("banana"), phm::invalid_argument);
  CHECK_THROWS_AS(m.sample(0), phm::invalid_argument);
}
