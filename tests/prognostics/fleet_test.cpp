// phm::prognostics::Fleet validation: every bad input names the unit, the row or the feature.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace pr = phm::prognostics;
using Catch::Matchers::Contains;

namespace {

pr::Fleet two_units() {
  pr::Fleet fleet{{"a", "b"}, {}};
  for (int u = 0; u < 2; ++u) {
    pr::UnitHistory unit{u == 0 ? "u0" : "u1", phm::Vector::LinSpaced(5, 1.0, 5.0), phm::Matrix::Ones(5, 2), true};
    fleet.units.push_back(unit);
  }
  return fleet;
}

}  // namespace

TEST_CASE("Fleet::validate accepts a good fleet and names the unit and row of a bad one", "[prognostics][fleet]") {
  auto fleet = two_units();
  REQUIRE_NOTHROW(fleet.validate());

  auto nan = fleet;
  nan.units[1].features(3, 1) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(nan.validate(), Contains("unit 'u1' row 3") && Contains("non-finite"));

  auto backwards = fleet;
  backwards.units[0].time[2] = backwards.units[0].time[1];
  REQUIRE_THROWS_WITH(backwards.validate(), Contains("unit 'u0' row 2") && Contains("strictly increasing"));

  auto one_row = fleet;
  one_row.units[1] = one_row.units[1].prefix(1);
  REQUIRE_THROWS_WITH(one_row.validate(), Contains("unit 'u1' has 1 row"));

  auto duplicate = fleet;
  duplicate.units[1].name = "u0";
  REQUIRE_THROWS_WITH(duplicate.validate(), Contains("unit 'u0' appears twice"));

  auto sizes = fleet;
  sizes.units[0].features = phm::Matrix::Ones(5, 3);
  REQUIRE_THROWS_WITH(sizes.validate(), Contains("unit 'u0' has 3 feature columns but 2"));

  auto short_features = fleet;
  short_features.units[0].features = phm::Matrix::Ones(4, 2);
  REQUIRE_THROWS_WITH(short_features.validate(), Contains("unit 'u0' has 5 times but 4 feature rows"));

  REQUIRE_THROWS_AS(pr::Fleet{}.validate(), phm::invalid_argument);
}

TEST_CASE("Fleet::select_features reorders columns and names a missing feature", "[prognostics][fleet]") {
  auto fleet = two_units();
  fleet.units[0].features.col(1).setConstant(7.0);
  const auto swapped = fleet.select_features({"b", "a"});
  REQUIRE(swapped.feature_names == std::vector<std::string>{"b", "a"});
  REQUIRE(swapped.units[0].features(0, 0) == 7.0);
  REQUIRE(swapped.units[0].features(0, 1) == 1.0);
  REQUIRE_THROWS_WITH(fleet.select_features({"a", "c"}), Contains("feature 'c' is missing") && Contains("a, b"));
  REQUIRE(fleet.without_unit(0).units.size() == 1);
  REQUIRE(fleet.without_unit(0).units[0].name == "u1");
}

TEST_CASE("Status and kind names round-trip", "[prognostics][fleet]") {
  for (auto s : {pr::RulStatus::ok, pr::RulStatus::beyond_horizon, pr::RulStatus::already_failed,
                 pr::RulStatus::insufficient_data})
    REQUIRE(pr::rul_status_from_string(pr::to_string(s)) == s);
  for (auto k : {pr::ModelKind::automatic, pr::ModelKind::exponential, pr::ModelKind::linear,
                 pr::ModelKind::particle_filter, pr::ModelKind::similarity, pr::ModelKind::weibull})
    REQUIRE(pr::model_kind_from_string(pr::to_string(k)) == k);
  REQUIRE(pr::indicator_kind_from_string("gmm_nll") == pr::IndicatorKind::gmm_nll);
  REQUIRE(pr::smoothing_kind_from_string("ewma") == pr::SmoothingKind::ewma);
  REQUIRE_THROWS_WITH(pr::model_kind_from_string("lstm"), Contains("unknown model 'lstm'"));
}
