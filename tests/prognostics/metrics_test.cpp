// phm::prognostics metrics against hand-computed values and the peers' known bugs.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using phm::Vector;
namespace pr = phm::prognostics;

namespace {

Vector vec(std::initializer_list<double> v) {
  Vector out(static_cast<phm::Index>(v.size()));
  phm::Index i = 0;
  for (const double x : v) out[i++] = x;
  return out;
}

// Unit with EoL 100, predictions at t = 0, 20, 40, 60, 80; true RUL 100 - t.
pr::RulTrajectory unit(std::initializer_list<double> predicted) {
  return {vec({0, 20, 40, 60, 80}), vec({100, 80, 60, 40, 20}), vec(predicted), 100.0};
}

}  // namespace

TEST_CASE("rmse, mae, bias: closed forms with d = predicted - true", "[prognostics][unit]") {
  const Vector pred = vec({1, 2, 3, 7}), truth = vec({1, 4, 3, 4});  // d = 0, -2, 0, 3
  REQUIRE(pr::rmse(pred, truth) == Approx(std::sqrt(13.0 / 4.0)).epsilon(1e-15));
  REQUIRE(pr::mae(pred, truth) == Approx(5.0 / 4.0).epsilon(1e-15));
  REQUIRE(pr::bias(pred, truth) == Approx(0.25).epsilon(1e-15));
  REQUIRE_THROWS_WITH(pr::rmse(pred, vec({1, 2})), Catch::Contains("4 entries but truth has 2"));
  REQUIRE_THROWS_WITH(pr::mae(Vector(), Vector()), Catch::Contains("empty"));
  REQUIRE_THROWS_WITH(pr::rmse(vec({NAN}), vec({1})), Catch::Contains("non-finite"));
}

TEST_CASE("phm08_score: asymmetric exponential penalty in time units", "[prognostics][unit]") {
  // IEEE PHM 2012 challenge scoring function (Nectoux et al. 2012), check values: s(-10) = e^(10/13) - 1 = 1.15811, s(+10) = e - 1, s(0) = 0.
  REQUIRE(pr::phm08_score(vec({0}), vec({10})) == Approx(std::exp(10.0 / 13.0) - 1).epsilon(1e-15));
  REQUIRE_THAT(pr::phm08_score(vec({0}), vec({10})), IsClose(1.15811, {.abs = 5e-6}));
  REQUIRE(pr::phm08_score(vec({20}), vec({10})) == Approx(std::exp(1.0) - 1).epsilon(1e-15));
  REQUIRE(pr::phm08_score(vec({5, 0, 20}), vec({5, 10, 10})) ==
          Approx(std::exp(10.0 / 13.0) + std::exp(1.0) - 2).epsilon(1e-15));  // a sum, late costs more
  // Normalised RUL with a nominal life of 100 time units: d = 0.1 -> 10 units late.
  REQUIRE(pr::phm08_score(vec({0.6}), vec({0.5}), {.time_scale = 100}) == Approx(std::exp(1.0) - 1).epsilon(1e-12));
  REQUIRE_THROWS_AS(pr::phm08_score(vec({1}), vec({1}), {.late_scale = 0}), phm::invalid_argument);
}

TEST_CASE("alpha_lambda_accuracy: the cone needs both bounds (not the MATLAB OR bug)", "[prognostics][unit]") {
  // lambda = 0.5: t_lambda = 50 -> first prediction at or after is t = 60 (index 3), r* = 40.
  const auto good = pr::alpha_lambda_accuracy(unit({90, 70, 50, 45, 20}), 0.2, 0.5);
  REQUIRE(good.index == 3);
  REQUIRE(good.time == 50.0);
  REQUIRE(good.lower == Approx(32.0));
  REQUIRE(good.upper == Approx(48.0));
  REQUIRE(good.accurate);
  // 49 > (1 + 0.2) 40: late. OR of the two one-sided tests (alphacalculate.m) would say accurate.
  REQUIRE_FALSE(pr::alpha_lambda_accuracy(unit({90, 70, 50, 49, 20}), 0.2, 0.5).accurate);
  REQUIRE_FALSE(pr::alpha_lambda_accuracy(unit({90, 70, 50, 31, 20}), 0.2, 0.5).accurate);
  REQUIRE(pr::alpha_lambda_accuracy(unit({90, 70, 50, 31, 20}), 0.2, 0.0).index == 0);
  REQUIRE_THROWS_WITH(pr::alpha_lambda_accuracy(unit({1, 1, 1, 1, 1}), 0.2, 0.9), Catch::Contains("no prediction"));
  REQUIRE_THROWS_AS(pr::alpha_lambda_accuracy(unit({1, 1, 1, 1, 1}), 0.2, 1.0), phm::invalid_argument);
}

TEST_CASE("prognostic_horizon: first entry into the alpha band, and the stay-inside variant", "[prognostics][unit]") {
  // band = 0.1 * 100 = 10: errors are 30, 5, 20, 4, 2 -> first inside at index 1, stays from index 3.
  const auto tr = unit({130, 85, 80, 44, 22});
  const auto first = pr::prognostic_horizon(tr, 0.1);
  REQUIRE(first.reached);
  REQUIRE(first.index == 1);
  REQUIRE(first.horizon == 80.0);
  REQUIRE(first.normalized == 0.8);
  const auto stays = pr::prognostic_horizon(tr, 0.1, true);
  REQUIRE(stays.index == 3);
  REQUIRE(stays.horizon == 40.0);
  const auto never = pr::prognostic_horizon(unit({0, 0, 0, 0, 0}), 0.1, true);
  REQUIRE_FALSE(never.reached);
  REQUIRE(never.horizon == 0.0);
}

TEST_CASE("relative accuracy and CRA are computed on the RUL", "[prognostics][unit]") {
  const auto tr = unit({90, 70, 50, 30, 25});
  // At lambda = 0.5 (index 3): RA = 1 - |40 - 30| / 40 = 0.75. On the EoL time (ProgPy) it would be
  // 1 - 10/100 = 0.9: the test would catch that.
  REQUIRE(pr::relative_accuracy(tr, 0.5) == Approx(0.75).epsilon(1e-15));
  // CRA over all: mean of 1 - {10/100, 10/80, 10/60, 10/40, 5/20}.
  const double expected = 1.0 - (0.1 + 0.125 + 10.0 / 60.0 + 0.25 + 0.25) / 5.0;
  REQUIRE(pr::cumulative_relative_accuracy(tr) == Approx(expected).epsilon(1e-15));
  REQUIRE(pr::cumulative_relative_accuracy(tr, 0.2) == Approx(1.0 - (0.1 + 0.125) / 2.0).epsilon(1e-15));
  pr::RulTrajectory bad = tr;
  bad.time[2] = 10;
  REQUIRE_THROWS_WITH(pr::relative_accuracy(bad), Catch::Contains("strictly increasing"));
  bad = tr;
  bad.end_of_life = 80;
  REQUIRE_THROWS_WITH(pr::relative_accuracy(bad), Catch::Contains("must exceed"));
}

TEST_CASE("monotonicity: |sum of signs| / (N - 1)", "[prognostics][unit]") {
  REQUIRE(pr::monotonicity(vec({5, 4, 3, 2})) == 1.0);
  REQUIRE(pr::monotonicity(vec({1, 2, 1, 2, 1})) == 0.0);
  REQUIRE(pr::monotonicity(vec({1, 2, 3, 2})) == Approx(1.0 / 3.0));
  REQUIRE_THROWS_AS(pr::monotonicity(vec({1})), phm::invalid_argument);
}
