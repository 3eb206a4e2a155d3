// The IEEE PHM 2012 challenge score and interval coverage against hand-computed values.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

namespace pr = phm::prognostics;

TEST_CASE("PHM 2012 accuracy matches the challenge definition", "[prognostics][score]") {
  // %Er = 100 (Act - pred)/Act; A = exp(-ln(.5) Er/5) for Er <= 0, exp(ln(.5) Er/20) for Er > 0.
  CHECK(std::abs(pr::phm2012_percent_error(110, 100) - (-10.0)) <= 1e-12);
  CHECK(std::abs(pr::phm2012_accuracy(110, 100) - 0.25) <= 1e-15);   // Er = -10 (late): 0.5^2
  CHECK(std::abs(pr::phm2012_accuracy(80, 100) - 0.5) <= 1e-15);     // Er = +20 (early): 0.5^1
  CHECK(std::abs(pr::phm2012_accuracy(105, 100) - 0.5) <= 1e-15);    // Er = -5
  CHECK(std::abs(pr::phm2012_accuracy(60, 100) - 0.25) <= 1e-15);    // Er = +40
  CHECK(pr::phm2012_accuracy(100, 100) == 1.0);
  CHECK(std::abs(pr::phm2012_accuracy(0, 5730) - std::pow(0.5, 5.0)) <= 1e-15);  // Er = 100: 0.03125
  const phm::Vector pred = (phm::Vector(3) << 110, 80, 100).finished();
  const phm::Vector truth = (phm::Vector(3) << 100, 100, 100).finished();
  CHECK(std::abs(pr::phm2012_score(pred, truth) - (0.25 + 0.5 + 1.0) / 3.0) <= 1e-15);
  CHECK_THROWS_AS(pr::phm2012_accuracy(10, 0), phm::invalid_argument);
  CHECK_THROWS_AS(pr::phm2012_accuracy(std::nan(""), 10), phm::invalid_argument);
}

TEST_CASE("interval coverage counts truths inside [lower, upper], +inf allowed", "[prognostics][score]") {
  const double inf = pr::infinity;
  const phm::Vector lo = (phm::Vector(4) << 0, 10, 50, 5).finished();
  const phm::Vector hi = (phm::Vector(4) << 20, inf, 60, 6).finished();
  const phm::Vector truth = (phm::Vector(4) << 20, 1000, 49, 5.5).finished();
  CHECK(pr::interval_coverage(lo, hi, truth) == 0.75);
  CHECK_THROWS_AS(pr::interval_coverage(hi, lo, truth), phm::invalid_argument);
}
