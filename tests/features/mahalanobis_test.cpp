#include <phm/features.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::features;

namespace {

Matrix gaussian_sample(Index n, const Matrix& l, const Vector& mu, std::uint64_t seed) {
  phm::Rng rng(seed);
  Matrix z(n, mu.size());
  for (Index i = 0; i < z.size(); ++i) z.data()[i] = phm::standard_normal(rng);
  return (z * l.transpose()).rowwise() + mu.transpose();
}

}  // namespace

TEST_CASE("MahalanobisModel: D² equals scikit-learn EmpiricalCovariance.mahalanobis", "[features][reference]") {
  const auto& ref = phm_test::features_reference();
  const Matrix x = phm_test::to_matrix(ref.at("pca").at("X"));
  const MahalanobisModel m = MahalanobisModel::fit(x, {.regularization = 0.0});
  CHECK(phm_test::max_rel_error(m.covariance(), phm_test::to_matrix(ref.at("mahal").at("covariance"))) < 1e-13);
  // pinvh vs Cholesky solve on a well-conditioned 5 × 5 covariance: ~1e-12 relative.
  CHECK(phm_test::max_rel_error(m.squared_distance(x), phm_test::to_vector(ref.at("mahal").at("d2"))) < 1e-11);
  // Maximum-likelihood fit: the mean D² over the fitting data is exactly D (trace identity).
  CHECK(m.squared_distance(x).mean() == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("MahalanobisModel: D² and NLL of a known Gaussian equal the closed forms", "[features][unit]") {
  Matrix cov(2, 2);
  cov << 4.0, 1.2, 1.2, 1.0;
  const Vector mu = (Vector(2) << 1.0, -2.0).finished();
  const MahalanobisModel m(mu, cov);
  Matrix x(3, 2);
  x << 1.0, -2.0, 3.0, 0.5, -1.0, -2.0;
  const Matrix inv = cov.inverse();  // 2 × 2 closed form is fine as an independent check
  const Vector d2 = m.squared_distance(x);
  for (Index r = 0; r < 3; ++r) {
    const Vector dx = x.row(r).transpose() - mu;
    CHECK_THAT(d2[r], IsClose(dx.dot(inv * dx), {.abs = 1e-15, .rel = 1e-14}));
    const double nll = 0.5 * dx.dot(inv * dx) + 0.5 * std::log(std::pow(2 * std::numbers::pi, 2) * cov.determinant());
    CHECK(m.negative_log_likelihood(x)[r] == Approx(nll).epsilon(1e-14));
  }
  CHECK(m.log_determinant() == Approx(std::log(cov.determinant())).epsilon(1e-14));
  CHECK(m.threshold(0.95) == Approx(5.991464547107979).epsilon(1e-13));
}

TEST_CASE("MahalanobisModel: the ellipse points lie on D² = χ²_2(level)", "[features][unit]") {
  Matrix cov(2, 2);
  cov << 2.0, -0.9, -0.9, 0.7;
  const MahalanobisModel m((Vector(2) << 0.3, 0.4).finished(), cov);
  const Matrix e = m.ellipse(0.95, 73);
  REQUIRE(e.rows() == 73);
  CHECK((e.row(0) - e.row(72)).cwiseAbs().maxCoeff() == 0.0);  // closed curve
  const Vector d2 = m.squared_distance(e);
  CHECK((d2.array() - m.threshold(0.95)).abs().maxCoeff() < 1e-12);
  const EllipseAxes ax = m.ellipse_axes(0.95);
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(cov);
  CHECK(ax.semi_axes[0] == Approx(std::sqrt(5.991464547107979 * eig.eigenvalues()[1])).epsilon(1e-12));
  CHECK(ax.semi_axes[1] == Approx(std::sqrt(5.991464547107979 * eig.eigenvalues()[0])).epsilon(1e-12));
  // The end of the major axis lies on the curve too.
  Matrix tip(1, 2);
  tip << ax.center[0] + ax.semi_axes[0] * std::cos(ax.angle), ax.center[1] + ax.semi_axes[0] * std::sin(ax.angle);
  CHECK(m.squared_distance(tip)[0] == Approx(m.threshold(0.95)).epsilon(1e-12));
  CHECK_THROWS_WITH(m.ellipse(0.95, 50, 0, 0), Catch::Contains("two different indices"));
  CHECK_THROWS_WITH(m.ellipse(1.0), Catch::Contains("level must be in (0, 1)"));
}

TEST_CASE("MahalanobisModel: 95 % threshold flags about 5 % of fresh Gaussian samples", "[features][property]") {
  Matrix l = Matrix::Identity(8, 8);
  l(3, 1) = 0.8;
  l(7, 2) = -1.5;
  const Vector mu = Vector::LinSpaced(8, -1.0, 1.0);
  const MahalanobisModel m = MahalanobisModel::fit(gaussian_sample(5000, l, mu, 21));
  const double far = false_alarm_rate(m, gaussian_sample(20000, l, mu, 22), 0.95);
  // Binomial sd at n = 20000 is 0.0015; estimating μ, Σ from 5000 samples adds ~0.0005 (Phase II);
  // 5 sd of slack.
  CHECK_THAT(far, IsClose(0.05, {.abs = 0.008}));
}

TEST_CASE("MahalanobisModel: near-singular covariance is regularized, and documented as such", "[features][unit]") {
  phm::Rng rng(4);
  Matrix x(100, 3);
  for (Index r = 0; r < 100; ++r) {
    x(r, 0) = phm::standard_normal(rng);
    x(r, 1) = 2.0 * x(r, 0);  // exactly collinear
    x(r, 2) = phm::standard_normal(rng);
  }
  const MahalanobisModel m = MahalanobisModel::fit(x);
  CHECK(m.regularization() >= 1e-6);
  CHECK(m.squared_distance(x).allFinite());
  // Without any regularization the factorization fails, so λ is raised and reported.
  const MahalanobisModel r = MahalanobisModel::fit(x, {.regularization = 0.0});
  CHECK(r.regularization_raised());
  CHECK(r.regularization() > 0.0);
  CHECK(r.squared_distance(x).allFinite());
}

TEST_CASE("MahalanobisModel: JSON round trip and bad input", "[features][unit]") {
  const Matrix x = gaussian_sample(50, Matrix::Identity(3, 3), Vector::Zero(3), 8);
  const MahalanobisModel m = MahalanobisModel::fit(x);
  const MahalanobisModel q = MahalanobisModel::from_json(nlohmann::json::parse(m.to_json().dump()));
  CHECK((q.squared_distance(x) - m.squared_distance(x)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(q.regularization() == m.regularization());
  CHECK_THROWS_WITH(MahalanobisModel::fit(x.topRows(3)), Catch::Contains("3 rows but a full covariance over 3"));
  CHECK_THROWS_WITH(m.squared_distance(Matrix::Zero(2, 4)), Catch::Contains("4 columns but the model has dimension 3"));
  Matrix notpd(2, 2);
  notpd << 1.0, 2.0, 2.0, 1.0;
  CHECK_THROWS_WITH(MahalanobisModel(Vector::Zero(2), notpd), Catch::Contains("not positive definite"));
  CHECK_THROWS_WITH(MahalanobisModel().threshold(), Catch::Contains("not been fitted"));
  CHECK_THROWS_WITH(MahalanobisModel::from_json({{"format", "phm.mahalanobis"}, {"version", 2}}),
                    Catch::Contains("version"));
}

TEST_CASE("MahalanobisModel: Hotelling thresholds match scipy and are rescaled to the estimator",
          "[features][reference]") {
  for (const auto& r : phm_test::features_reference().at("hotelling")) {
    const Index n = r[0], d = r[1];
    const double level = r[2], new_s = r[3], fitted_s = r[4];
    const Matrix x = gaussian_sample(n, Matrix::Identity(d, d), Vector::Zero(d), 40);
    const MahalanobisModel s = MahalanobisModel::fit(x, {.estimator = CovarianceEstimator::unbiased});
    CHECK(s.threshold(level, ThresholdRule::hotelling_new) == Approx(new_s).epsilon(1e-11));
    CHECK(s.threshold(level, ThresholdRule::hotelling_fitted) == Approx(fitted_s).epsilon(1e-11));
    const MahalanobisModel ml = MahalanobisModel::fit(x);
    const double nn = static_cast<double>(n);
    CHECK(ml.threshold(level, ThresholdRule::hotelling_new) == Approx(new_s * nn / (nn - 1)).epsilon(1e-11));
  }
  Matrix cov = Matrix::Identity(2, 2);
  CHECK_THROWS_WITH(MahalanobisModel(Vector::Zero(2), cov).threshold(0.95, ThresholdRule::hotelling_new),
                    Catch::Contains("built from parameters"));
}

TEST_CASE("MahalanobisModel: with few healthy windows the Hotelling thresholds keep 5 % false alarms, chi2 does not",
          "[features][property]") {
  // n = 50 windows in d = 8: χ²_8(0.95) = 15.5 flags ~15 % of new Gaussian windows (scipy: 0.155 for
  // the ML covariance), the Phase II threshold 5 %; in-sample windows: Phase I threshold 5 %.
  const Index n = 50, d = 8, reps = 300, fresh = 100;
  Matrix l = Matrix::Identity(d, d);
  l(2, 0) = 0.7;
  const Vector mu = Vector::Zero(d);
  double far_chi2 = 0, far_new = 0, far_fitted = 0;
  for (Index r = 0; r < reps; ++r) {
    const Matrix x = gaussian_sample(n, l, mu, 1000 + static_cast<std::uint64_t>(r));
    const MahalanobisModel m = MahalanobisModel::fit(x, {.regularization = 0.0});
    const Vector d2 = m.squared_distance(gaussian_sample(fresh, l, mu, 5000 + static_cast<std::uint64_t>(r)));
    far_chi2 += exceedance_rate(d2, m.threshold(0.95));
    far_new += exceedance_rate(d2, m.threshold(0.95, ThresholdRule::hotelling_new));
    far_fitted += exceedance_rate(m.squared_distance(x), m.threshold(0.95, ThresholdRule::hotelling_fitted));
  }
  // Averages over 300 fits: between-fit spread dominates, sd ≈ 0.002; margins are ~4 sd.
  CHECK_THAT(far_chi2 / reps, IsClose(0.155, {.abs = 0.015}));
  CHECK_THAT(far_new / reps, IsClose(0.05, {.abs = 0.008}));
  CHECK_THAT(far_fitted / reps, IsClose(0.05, {.abs = 0.008}));
}
