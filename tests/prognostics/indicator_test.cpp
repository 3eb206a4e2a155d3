// Run-to-failure indicators: robust references, causal smoothing, life-fraction trendability, fusion.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include "synthetic.hpp"

#include <cmath>

namespace pr = phm::prognostics;

TEST_CASE("RobustScale: one outlier does not blow up the scale", "[prognostics][indicator]") {
  phm::Matrix X(9, 1);
  X << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const auto clean = pr::RobustScale::fit(X);
  CHECK(clean.location[0] == 5.0);
  CHECK(std::abs(clean.scale[0] - 1.4826 * 2.0) <= 1e-12);  // MAD of 1..9 is 2
  X(8, 0) = 1e6;
  const auto dirty = pr::RobustScale::fit(X);
  CHECK(dirty.location[0] == 5.0);
  CHECK(std::abs(dirty.scale[0] - 1.4826 * 2.0) <= 1e-12);
  phm::Matrix constant = phm::Matrix::Constant(5, 1, 3.0);
  CHECK(pr::RobustScale::fit(constant).scale[0] == 1.0);  // zero spread maps to 0, not NaN
}

TEST_CASE("moving median and EWMA are causal and match hand values", "[prognostics][indicator]") {
  const phm::Vector x = (phm::Vector(6) << 1, 5, 2, 8, 3, 100).finished();
  const phm::Vector m = pr::moving_median(x, 3);
  const phm::Vector expect = (phm::Vector(6) << 1, 3, 2, 5, 3, 8).finished();
  CHECK(m == expect);
  const phm::Vector e = pr::ewma(x, 0.5);
  CHECK(e[1] == 3.0);
  CHECK(e[2] == 2.5);
  phm::Vector changed = x;
  changed[5] = -7;  // a future value changes nothing before it
  CHECK(pr::moving_median(changed, 3).head(5) == m.head(5));
  CHECK(pr::ewma(changed, 0.5).head(5) == e.head(5));
  CHECK_THROWS_AS(pr::moving_median(x, 0), phm::invalid_argument);
  CHECK_THROWS_AS(pr::ewma(x, 0.0), phm::invalid_argument);
}

TEST_CASE("trendability over life fractions handles unequal lengths", "[prognostics][indicator]") {
  // Two units, lengths 11 and 31, the same shape over life fraction: trendability 1.
  std::vector<phm::Vector> t{phm::Vector::LinSpaced(11, 0, 100), phm::Vector::LinSpaced(31, 0, 300)};
  std::vector<phm::Vector> y{(t[0] / 100).array().square().matrix(), (t[1] / 300).array().square().matrix()};
  const auto q = pr::indicator_quality(t, y);
  CHECK(std::abs(q.trendability - 1.0) <= 1e-3);  // linear interpolation of a parabola on the 100-point grid
  CHECK(q.monotonicity == 1.0);
  CHECK(q.prognosability == 1.0);  // equal end values: std 0
  const phm::Vector r = pr::resample_life_fraction(t[1], y[1], 4);
  CHECK(std::abs(r[3] - 1.0) <= 1e-15);
  CHECK(std::abs(r[0]) <= 1e-15);
}

TEST_CASE("fused weights pick the trending features with their signs and ignore noise", "[prognostics][indicator]") {
  const auto fleet = synthetic::exponential_fleet(5, 0.05, 3);
  std::vector<phm::Vector> times;
  std::vector<phm::Matrix> z;
  for (const auto& u : fleet.units) {
    times.push_back(u.time);
    z.push_back(pr::RobustScale::fit(u.features.topRows(10)).transform(u.features));
  }
  const auto fused = pr::learn_fused_weights(times, z);
  CHECK(std::abs(fused.weights.cwiseAbs().sum() - 1.0) <= 1e-12);
  CHECK(fused.weights[0] >= 0);
  CHECK(fused.weights[1] <= 0);
  CHECK(std::abs(fused.weights[0]) + std::abs(fused.weights[1]) > 0.99);
  CHECK(fused.quality.trendability > 0.9);
}
