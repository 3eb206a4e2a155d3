// Tests of phm::health: indicators, Eqs. (4)–(6) and quality metrics against numpy/scikit-learn.
#include <catch2/catch.hpp>

#include <phm/health.hpp>
#include <phm/io.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>
#include <string>

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::health;

namespace {

const nlohmann::json& ref() {
  static const nlohmann::json doc = phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/health/reference.json");
  return doc;
}

Matrix matrix(const nlohmann::json& rows) {
  Matrix M(static_cast<Index>(rows.size()), static_cast<Index>(rows[0].size()));
  for (Index i = 0; i < M.rows(); ++i)
    for (Index j = 0; j < M.cols(); ++j) M(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return M;
}

Vector vec(const nlohmann::json& a) {
  const auto v = a.get<std::vector<double>>();
  return Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size()));
}

}  // namespace

TEST_CASE("MahalanobisIndicator: D² equals scikit-learn's EmpiricalCovariance on standardised data",
          "[health][reference]") {
  MahalanobisOptions mo;
  mo.reg_covar = 0.0;  // scikit-learn's EmpiricalCovariance is not regularised
  const MahalanobisIndicator m = MahalanobisIndicator::fit(matrix(ref()["X"]), mo);
  const Vector d2 = m.evaluate(matrix(ref()["Xtest"]));
  const Vector expect = vec(ref()["mahalanobis"]);
  // Same formula, triangular solve here vs pinvh there: rounding of a 3 x 3 problem only.
  CHECK((d2 - expect).cwiseAbs().maxCoeff() < 1e-10 * expect.cwiseAbs().maxCoeff());
  CHECK(m.chi2_threshold(0.95) == Approx(ref()["chi2_95_d3"].get<double>()).epsilon(1e-12));
  const auto back = indicator_from_json(nlohmann::json::parse(m.to_json().dump()));
  CHECK((back->evaluate(matrix(ref()["Xtest"])).array() == d2.array()).all());
}

TEST_CASE("GmmNllIndicator: with one component it is the affine map ½D² + ½log|2πΣ| of Mahalanobis",
          "[health][property]") {
  const Matrix X = matrix(ref()["X"]), Xt = matrix(ref()["Xtest"]);
  GmmNllOptions o;
  o.n_components = 1;
  const GmmNllIndicator g = GmmNllIndicator::fit(X, o);
  const MahalanobisIndicator m = MahalanobisIndicator::fit(X);  // reg 1e-6 on both sides
  const double logdet = std::log((2.0 * std::numbers::pi * m.covariance()).llt().matrixL().toDenseMatrix().diagonal().array().square().prod());
  const Vector expect = 0.5 * m.evaluate(Xt).array() + 0.5 * logdet;
  // EM's one M-step and the direct estimate differ by summation order only.
  CHECK((g.evaluate(Xt) - expect).cwiseAbs().maxCoeff() < 1e-10 * expect.cwiseAbs().maxCoeff());
  const auto back = indicator_from_json(nlohmann::json::parse(g.to_json().dump()));
  CHECK(std::string(back->name()) == "gmm_nll");
  CHECK((back->evaluate(Xt).array() == g.evaluate(Xt).array()).all());
}

TEST_CASE("GmmNllIndicator: reads the older bare phm.gmm file with a top-level standardizer", "[health][unit]") {
  const Matrix X = matrix(ref()["X"]), Xt = matrix(ref()["Xtest"]);
  GmmNllOptions o;
  o.n_components = 2;
  const GmmNllIndicator g = GmmNllIndicator::fit(X, o);
  // The layout `phm gmm fit` wrote before the two model files became one.
  nlohmann::json old = g.model().to_json();
  old["standardizer"] = g.standardizer()->to_json();
  old["columns"] = {"a", "b", "c"};
  REQUIRE(old["format"] == "phm.gmm");
  const auto back = indicator_from_json(nlohmann::json::parse(old.dump()));
  CHECK(std::string(back->name()) == "gmm_nll");
  CHECK((back->evaluate(Xt) - g.evaluate(Xt)).cwiseAbs().maxCoeff() <= 1e-12 * (1 + g.evaluate(Xt).cwiseAbs().maxCoeff()));
  old.erase("standardizer");  // without a scaler the mixture scores the raw rows
  const Vector raw = GmmNllIndicator::from_json(old).evaluate(Xt);
  CHECK((raw + g.model().score_samples(Xt)).cwiseAbs().maxCoeff() <= 1e-12 * (1 + raw.cwiseAbs().maxCoeff()));
}

TEST_CASE("GmmNllIndicator: BIC selection over K and a bimodal healthy set beats Mahalanobis", "[health][property]") {
  // Healthy data in two clusters; a "degraded" point sits between them, where Mahalanobis is
  // blind (near the overall mean) and the mixture density is low.
  Matrix X(400, 2);
  phm::Rng rng(21);
  for (Index n = 0; n < 400; ++n) {
    const double c = n < 200 ? -4.0 : 4.0;
    X.row(n) << c + 0.5 * phm::standard_normal(rng), 0.5 * phm::standard_normal(rng);
  }
  GmmNllOptions o;
  o.select.k_max = 4;
  o.select.fit.n_init = 2;
  const GmmNllIndicator g = GmmNllIndicator::fit(X, o);
  REQUIRE(g.selection().has_value());
  CHECK(g.model().n_components() == 2);
  CHECK(g.selection()->candidates.size() == 4);
  const MahalanobisIndicator m = MahalanobisIndicator::fit(X);
  const Matrix mid = (Matrix(1, 2) << 0.0, 0.0).finished();
  const Vector hg = g.evaluate(X), hm = m.evaluate(X);
  CHECK(g.evaluate(mid)[0] > quantile(hg, 0.999));  // flagged by the mixture
  CHECK(m.evaluate(mid)[0] < quantile(hm, 0.05));   // looks healthier than most healthy data
}

TEST_CASE("HealthReference: HI_H, σ_H, HI_F and Normalized-RUL equal numpy's (Eqs. 5–6)", "[health][reference]") {
  const HealthReference r = HealthReference::from_healthy(vec(ref()["healthy_hi"]));
  CHECK(r.hi_h == Approx(ref()["hi_h"].get<double>()).epsilon(1e-15));
  CHECK(r.sigma_h == Approx(ref()["sigma_h"].get<double>()).epsilon(1e-13));
  CHECK(r.hi_f == Approx(ref()["hi_f"].get<double>()).epsilon(1e-13));
  CHECK(r.k == 7.0);
  const Vector got = r.normalized_rul(vec(ref()["test_hi"])), expect = vec(ref()["normalized_rul"]);
  CHECK((got - expect).cwiseAbs().maxCoeff() < 1e-13);
  CHECK(r.normalized_rul(r.hi_h) == 1.0);
  CHECK(r.normalized_rul(r.hi_f) == 0.0);
  CHECK(r.normalized_rul(r.hi_h + 3.5 * r.sigma_h) == Approx(0.5).epsilon(1e-14));
  CHECK_THROWS_AS(HealthReference::from_healthy(Vector::Constant(5, 2.0)), phm::invalid_argument);
}

TEST_CASE("mode_medians and mode_table: Eq. (4) per mode, with AUC and beyond-failure fractions", "[health][unit]") {
  const Vector hi = (Vector(9) << 1, 2, 3, 2, 2, 4, 10, 11, 30).finished();
  const std::vector<int> modes{0, 0, 0, 1, 1, 1, 2, 2, 2};
  const auto med = mode_medians(hi, modes);
  CHECK(med.at(0) == 2.0);
  CHECK(med.at(1) == 2.0);
  CHECK(med.at(2) == 11.0);
  CHECK(median((Vector(4) << 4, 1, 3, 2).finished()) == 2.5);
  const HealthReference r = HealthReference::from_healthy(select_modes(hi, modes, {0}), 7.0);
  const auto table = mode_table(hi, modes, r, {0});
  REQUIRE(table.size() == 3);
  CHECK(table[2].auc == 1.0);
  CHECK(table[0].auc == 0.5);
  CHECK(table[2].count == 3);
  CHECK(table[2].normalized_rul == 0.0);  // 11 >> HI_F = 2 + 7·0.816
  CHECK(table[2].beyond_failure == 1.0);
  CHECK(table[1].beyond_failure == 0.0);
  CHECK(table[1].q95 == Approx(3.8));  // numpy.quantile([2, 2, 4], 0.95)
}

TEST_CASE("Quality metrics: monotonicity, trendability, prognosability equal numpy's", "[health][reference]") {
  std::vector<Vector> seqs;
  for (const auto& s : ref()["sequences"]) seqs.push_back(vec(s));
  CHECK(monotonicity(seqs) == Approx(ref()["monotonicity"].get<double>()).epsilon(1e-14));
  CHECK(trendability(seqs) == Approx(ref()["trendability"].get<double>()).epsilon(1e-12));
  CHECK(prognosability(seqs) == Approx(ref()["prognosability"].get<double>()).epsilon(1e-12));
  CHECK(phm::rank_auc(vec(ref()["auc_positives"]), vec(ref()["auc_negatives"])) ==
        Approx(ref()["auc"].get<double>()).epsilon(1e-14));
}

TEST_CASE("Quality metrics: hand cases and edge cases", "[health][unit]") {
  const Vector up = (Vector(5) << 1, 2, 3, 4, 5).finished();
  const Vector alt = (Vector(5) << 1, 2, 1, 2, 1).finished();
  CHECK(monotonicity({up}) == 1.0);
  CHECK(monotonicity({alt}) == 0.0);
  // The erroneous "sum of differences" variant would give 4/4 = 1 for {1, 5, 4, 3, 2}: signs give 2/4.
  CHECK(monotonicity({(Vector(5) << 1, 5, 4, 3, 2).finished()}) == 0.5);
  CHECK(trendability({up, up, 2.0 * up}) == Approx(1.0));
  CHECK(trendability({up, Vector::Constant(5, 3.0)}) == 0.0);
  CHECK(trendability({up}) == 1.0);
  CHECK(prognosability({up, up}) == 1.0);  // identical failure values
  CHECK(prognosability({Vector::Constant(3, 1.0), Vector::Constant(3, 2.0)}) == 0.0);
  CHECK(phm::rank_auc((up.array() + 10.0).matrix(), up) == 1.0);
  CHECK(phm::rank_auc(up, up) == 0.5);
  CHECK_THROWS_AS(trendability({up, alt.head(3)}), phm::invalid_argument);
  CHECK_THROWS_AS(monotonicity({Vector::Ones(1)}), phm::invalid_argument);
  CHECK_THROWS_AS(phm::rank_auc(up, Vector(0)), phm::invalid_argument);
}

TEST_CASE("quality_metrics: window trajectories along the severity order", "[health][unit]") {
  // Three modes, two windows each, HI rising with the mode index.
  const Vector hi = (Vector(6) << 1.0, 1.1, 2.0, 2.2, 3.0, 3.3).finished();
  const std::vector<int> modes{0, 0, 1, 1, 2, 2};
  const QualityMetrics q = quality_metrics(hi, modes, {0, 1, 2}, {0});
  CHECK(q.monotonicity == 1.0);
  CHECK(q.median_monotonicity == 1.0);
  CHECK(q.trendability == Approx(1.0));
  CHECK(q.mean_auc == 1.0);
  CHECK(q.min_auc == 1.0);
}

TEST_CASE("Indicators: invalid input is rejected with a message", "[health][unit]") {
  const Matrix X = matrix(ref()["X"]);
  const MahalanobisIndicator m = MahalanobisIndicator::fit(X);
  CHECK_THROWS_WITH(m.evaluate(Matrix::Zero(2, 5)), Catch::Contains("columns"));
  Matrix constant = X;
  constant.col(1).setConstant(3.0);
  MahalanobisOptions raw;
  raw.standardize = false;
  raw.reg_covar = 0.0;
  CHECK_THROWS_WITH(MahalanobisIndicator::fit(constant, raw), Catch::Contains("positive definite"));
  CHECK_THROWS_AS(MahalanobisIndicator::fit(X.topRows(2)), phm::invalid_argument);
  CHECK_THROWS_AS(indicator_from_json(nlohmann::json::parse(R"({"format":"phm.other","version":1})")),
                  phm::invalid_argument);
  CHECK_THROWS_AS(mode_medians(Vector::Ones(3), {0, 1}), phm::invalid_argument);
}
