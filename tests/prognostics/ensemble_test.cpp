// Mixtures of RUL distributions against the closed form of two Gaussians, stacking weights against a
// hand-solved maximum, split-conformal calibration against its coverage guarantee, and the estimator's
// ensemble / calibration on synthetic fleets with known lives.
#include <phm/prognostics.hpp>

#include <boost/math/distributions/normal.hpp>
#include <catch2/catch.hpp>

#include "synthetic.hpp"

#include <algorithm>
#include <cmath>

namespace pr = phm::prognostics;

namespace {

/// Member whose quantile grid holds the exact N(mu, sd) quantiles at (k + ½)/K.
pr::RulDistribution gaussian_member(double mu, double sd, int k) {
  const boost::math::normal n(mu, sd);
  pr::RulDistribution d;
  for (int i = 0; i < k; ++i) d.quantiles.push_back(boost::math::quantile(n, (i + 0.5) / k));
  return d;
}

/// Quantile of w1 N(m1, s1) + w2 N(m2, s2) by bisection on the exact CDF (the closed form).
double mixture_quantile(double w1, double m1, double s1, double m2, double s2, double p) {
  const boost::math::normal a(m1, s1), b(m2, s2);
  double lo = -1e3, hi = 1e3;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (w1 * boost::math::cdf(a, mid) + (1 - w1) * boost::math::cdf(b, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("mix_rul_distributions: two Gaussian members against the closed-form mixture quantiles", "[prognostics][ensemble]") {
  const std::vector<pr::RulDistribution> members{gaussian_member(100, 10, 2000), gaussian_member(160, 20, 2000)};
  pr::PredictSettings s;
  s.level = 0.9;
  s.point_quantile = 0.25;
  s.quantile_grid = 3;
  const auto d = pr::mix_rul_distributions(members, {0.3, 0.7}, 0.0, s);
  // The atoms are 1/2000-quantile spaced; the interpolated quantile lies within one atom spacing
  // 1/(K·f(x)) of the exact one: ≈ 0.067 time units at the 5 % quantile, where the density f is lowest.
  constexpr double tol = 0.07;
  CHECK(std::abs(d.lower - mixture_quantile(0.3, 100, 10, 160, 20, 0.05)) <= tol);
  CHECK(std::abs(d.upper - mixture_quantile(0.3, 100, 10, 160, 20, 0.95)) <= tol);
  CHECK(std::abs(d.median - mixture_quantile(0.3, 100, 10, 160, 20, 0.5)) <= tol);
  CHECK(std::abs(d.point - mixture_quantile(0.3, 100, 10, 160, 20, 0.25)) <= tol);
  CHECK(std::abs(d.mean - (0.3 * 100 + 0.7 * 160)) <= 1e-6);  // the grids are symmetric: exact means
  REQUIRE(d.quantiles.size() == 3);
  CHECK(std::abs(d.quantiles[1] - d.median) <= 1e-12);
  CHECK(d.status == pr::RulStatus::ok);
  CHECK(d.probability_beyond_horizon <= 1e-12);

  // One member: the mixture reproduces its own grid at the grid's probabilities (to the rounding of the
  // cumulative weights).
  pr::PredictSettings one = s;
  one.quantile_grid = 2000;
  const auto self = pr::mix_rul_distributions({members[0]}, {1.0}, 0.0, one);
  for (std::size_t k : {0u, 17u, 999u, 1999u}) CHECK(std::abs(self.quantiles[k] - members[0].quantiles[k]) <= 1e-9);

  // Mass beyond the horizon: 60 % of the atoms at +inf gives a median that does not cross.
  pr::RulDistribution never;
  never.quantiles.assign(2000, pr::infinity);
  pr::PredictSettings h = s;
  h.horizon = 500;
  const auto mixed = pr::mix_rul_distributions({members[0], never}, {0.4, 0.6}, 100.0, h);
  CHECK(mixed.status == pr::RulStatus::beyond_horizon);
  CHECK(mixed.median == 400.0);
  CHECK(std::isinf(mixed.upper));
  CHECK(std::abs(mixed.probability_beyond_horizon - 0.6) <= 1e-12);
  CHECK(std::abs(mixed.lower - mixture_quantile(1.0, 100, 10, 0, 1, 0.05 / 0.4)) <= tol);

  CHECK_THROWS_AS(pr::mix_rul_distributions(members, {0.0, 0.0}, 0.0, s), phm::invalid_argument);
  CHECK_THROWS_AS(pr::mix_rul_distributions({members[0], gaussian_member(1, 1, 10)}, {1, 1}, 0.0, s), phm::invalid_argument);
}

TEST_CASE("stacking_weights: the maximum of the log score", "[prognostics][ensemble]") {
  // Rows (2, 1) three times and (1, 2) twice: Σ log mix = 3 log(1 + w) + 2 log(2 − w), maximal at w = 4/5.
  phm::Matrix p(5, 2);
  p << 2, 1, 2, 1, 2, 1, 1, 2, 1, 2;
  const auto w = pr::stacking_weights(p, 5000);
  CHECK(std::abs(w[0] - 0.8) <= 1e-6);
  CHECK(std::abs(w[0] + w[1] - 1.0) <= 1e-12);
  // A model that is better on every row takes (almost) all the weight.
  phm::Matrix q(4, 3);
  q << 1, 0.1, 0.02, 2, 0.3, 0.1, 0.5, 0.05, 0.01, 1, 0.2, 0.2;
  CHECK(pr::stacking_weights(q)[0] >= 0.999);
  CHECK_THROWS_AS(pr::stacking_weights(phm::Matrix::Constant(2, 2, -1.0)), phm::invalid_argument);
}

TEST_CASE("grid_density: the Gaussian kernel of the atoms", "[prognostics][ensemble]") {
  const std::vector<double> atoms{0.0, 1.0, pr::infinity, pr::infinity};
  const double h = 0.5;
  const double expect = (std::exp(-0.5 * 4.0) + std::exp(-0.5 * 0.0)) / (4 * h * std::sqrt(2 * M_PI));
  CHECK(std::abs(pr::grid_density(atoms, 1.0, h) - expect) <= 1e-15);
}

TEST_CASE("calibrate_intervals: split-conformal coverage within binomial bounds on exchangeable rows",
          "[prognostics][ensemble][calibration]") {
  // Truth r = 100 + 20·ε with ε standard normal, intervals [90, 110] that cover only 38 %.
  phm::Rng rng(7);
  const auto draw = [&](std::size_t n, std::vector<double>& lo, std::vector<double>& hi, std::vector<double>& y) {
    for (std::size_t i = 0; i < n; ++i) {
      y.push_back(std::max(0.0, 100 + 20 * phm::standard_normal(rng)));
      lo.push_back(90);
      hi.push_back(110);
    }
  };
  std::vector<double> lo, hi, y;
  draw(399, lo, hi, y);
  for (const auto kind : {pr::CalibrationKind::additive, pr::CalibrationKind::log}) {
    const auto c = pr::calibrate_intervals(lo, hi, y, 0.9, kind, 2.0);
    // The conformal offset is the ⌈(n + 1)·0.9⌉ = 360th smallest score (checked directly).
    std::vector<double> scores;
    for (std::size_t i = 0; i < y.size(); ++i)
      scores.push_back(std::max(c.to_scale(lo[i]) - c.to_scale(y[i]), c.to_scale(y[i]) - c.to_scale(hi[i])));
    std::sort(scores.begin(), scores.end());
    CHECK(c.offset == scores[359]);
    // Fresh rows from the same law: marginal coverage is in [0.9, 0.9 + 1/400]; on 20 000 rows the binomial
    // standard deviation is ≈ 0.0021, so [0.9 − 4σ, 0.9025 + 4σ] = [0.8915, 0.911] fails a correct method
    // with probability < 1e-4 (and the randomness of the calibration set adds ≈ 0.015 sd — take 0.87 … 0.935).
    std::vector<double> tl, th, ty;
    draw(20000, tl, th, ty);
    std::size_t covered = 0;
    for (std::size_t i = 0; i < ty.size(); ++i) {
      double a = tl[i], b = th[i];
      c.apply(a, b);
      covered += ty[i] >= a && ty[i] <= b ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / static_cast<double>(ty.size());
    CHECK(coverage >= 0.87);
    CHECK(coverage <= 0.935);
  }
  CHECK_THROWS_AS(pr::calibrate_intervals({1}, {2}, {1, 2}, 0.9, pr::CalibrationKind::additive, 0), phm::invalid_argument);
  CHECK_THROWS_AS(pr::calibrate_intervals({1}, {2}, {1}, 0.9, pr::CalibrationKind::log, 0), phm::invalid_argument);
}

TEST_CASE("RulEstimator ensemble: stacking weights concentrate on the model that is right", "[prognostics][ensemble]") {
  // Exponential degradation with little noise: the exponential model tracks each unit, the Weibull model
  // only knows the spread of the lives; the log score must give the exponential model the weight.
  const auto fleet = synthetic::exponential_fleet(8, 0.02, 5);
  pr::RulEstimatorOptions o;
  o.samples = 400;
  o.baseline.fleet_scale = true;
  o.model = pr::ModelKind::ensemble;
  o.candidates = {pr::ModelKind::weibull, pr::ModelKind::exponential};
  const auto est = pr::RulEstimator::fit(fleet, o);
  const auto& r = est.selection_report();
  REQUIRE(r.weights.size() == 2);
  CHECK(r.weights[1] >= 0.9);
  REQUIRE(r.models.size() == 3);
  CHECK(r.models[2].model == "ensemble");
  CHECK(est.model() == pr::ModelKind::ensemble);
  // The document round trip predicts the same bytes.
  const auto back = pr::RulEstimator::from_json(est.to_json());
  const auto unit = synthetic::exponential_fleet(1, 0.02, 77, 30).units.front().prefix(60);
  const auto a = est.predict(unit, 0.9), b = back.predict(unit, 0.9);
  CHECK(a.model == "ensemble");
  CHECK(a.rul == b.rul);
  CHECK(a.lower == b.lower);
  CHECK(a.upper == b.upper);
}

TEST_CASE("RulEstimator calibration: leave-one-unit-out coverage reaches the level; new units within binomial bounds",
          "[prognostics][ensemble][calibration]") {
  // The linear model on exponential growth: its intervals are too narrow (coverage well below 90 %).
  const auto fleet = synthetic::exponential_fleet(12, 0.05, 9);
  pr::RulEstimatorOptions o;
  o.samples = 400;
  o.baseline.fleet_scale = true;
  o.model = pr::ModelKind::linear;
  o.loo_random_cuts = 6;
  o.calibration = pr::CalibrationKind::additive;
  const auto est = pr::RulEstimator::fit(fleet, o);
  const auto& r = est.selection_report();
  REQUIRE(r.models.size() == 1);
  CHECK(r.models[0].coverage < 0.8);
  CHECK(r.calibrated_coverage >= 0.9);
  // New units from the same generator cut at random fractions in [0.3, 0.9]: 30 × 4 = 120 rows; the coverage
  // of a correct 90 % method lies in [0.83, 0.96] with probability > 0.99 (binomial, n = 120).
  const auto test = synthetic::exponential_fleet(30, 0.05, 1234, 40);
  phm::Rng rng(3);
  std::size_t covered = 0, rows = 0;
  for (const auto& u : test.units)
    for (int c = 0; c < 4; ++c) {
      const double f = 0.3 + 0.6 * phm::uniform01(rng);
      const auto cut = std::max<phm::Index>(2, static_cast<phm::Index>(f * static_cast<double>(u.rows())));
      const auto p = est.predict(u.prefix(cut), 0.9);
      const double truth = u.last_time() - p.time;
      covered += truth >= p.lower && truth <= p.upper ? 1 : 0;
      ++rows;
    }
  const double coverage = static_cast<double>(covered) / static_cast<double>(rows);
  CHECK(coverage >= 0.83);
  CHECK(coverage <= 0.96);
  const auto back = pr::RulEstimator::from_json(est.to_json());
  const auto u = test.units.front().prefix(50);
  CHECK(back.predict(u, 0.9).upper == est.predict(u, 0.9).upper);
}

TEST_CASE("RulEstimator evaluation: K folds and random cuts, same rows for any thread count", "[prognostics][ensemble]") {
  const auto fleet = synthetic::exponential_fleet(7, 0.05, 11);
  pr::RulEstimatorOptions o;
  o.samples = 200;
  o.baseline.fleet_scale = true;
  o.candidates = {pr::ModelKind::linear, pr::ModelKind::similarity};
  o.loo_folds = 3;
  o.loo_random_cuts = 4;
  o.selection_metric = pr::SelectionMetric::rmse;
  o.threads = 1;
  const auto one = pr::RulEstimator::fit(fleet, o);
  o.threads = 2;
  const auto two = pr::RulEstimator::fit(fleet, o);
  const auto& a = one.selection_report().models, &b = two.selection_report().models;
  REQUIRE(a.size() == 2);
  REQUIRE(a[0].true_rul.size() == 7u * 4u);  // every unit held out once, 4 cuts each
  CHECK(a[0].predicted_rul == b[0].predicted_rul);
  CHECK(a[1].upper == b[1].upper);
  // Fold 0 holds out units 0, 3, 6 (i mod 3): the first rows belong to unit 0, then unit 3.
  CHECK(a[0].units[0] == fleet.units[0].name);
  CHECK(a[0].units[4] == fleet.units[3].name);
  // Random cuts lie in [0.3, 0.9] of the life (to one row), and the score is 1 − RMSE / mean RUL.
  double sq = 0, mean = 0;
  for (std::size_t i = 0; i < a[0].true_rul.size(); ++i) {
    const auto& unit = *std::find_if(fleet.units.begin(), fleet.units.end(), [&](const auto& u) { return u.name == a[0].units[i]; });
    const double f = a[0].cut_time[i] / unit.last_time();
    CHECK(f >= 0.3 - 1e-12);
    CHECK(f <= 0.9 + 5.0 / unit.last_time());
    sq += (a[0].predicted_rul[i] - a[0].true_rul[i]) * (a[0].predicted_rul[i] - a[0].true_rul[i]);
    mean += a[0].true_rul[i];
  }
  const double n = static_cast<double>(a[0].true_rul.size());
  CHECK(std::abs(a[0].score - (1 - std::sqrt(sq / n) / (mean / n))) <= 1e-12);
  pr::RulEstimatorOptions bad = o;
  bad.loo_folds = 1;
  CHECK_THROWS_AS(pr::RulEstimator::fit(fleet, bad), phm::invalid_argument);
}
