// Physics-aided check with known truth: drivetrains of phm::dynamics whose bearing wears until
// its Coulomb torque doubles (docs/fleet.md §3); RUL predictions against the exact failure ages.
#include <phm/fleet.hpp>
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

namespace {
using phm::fleet::PhysicsFleetOptions;
}

TEST_CASE("physics fleet: exact failure ages, deterministic, the wear shows in the features", "[fleet][physics]") {
  const PhysicsFleetOptions options{.units = 3, .seed = 5};
  const auto a = phm::fleet::simulate_run_to_failure(options);
  const auto b = phm::fleet::simulate_run_to_failure(options);
  REQUIRE(a.fleet.units.size() == 3);
  REQUIRE_NOTHROW(a.fleet.validate());
  const auto kurtosis = a.fleet.feature_index("alpha_kurtosis");
  for (std::size_t u = 0; u < 3; ++u) {
    const auto& unit = a.fleet.units[u];
    CHECK(unit.last_time() == a.failure_times[u]);  // the last inspection is the failure itself
    CHECK(unit.features == b.fleet.units[u].features);
    // T = ln(τf/τ0)/b_u with b_u = b·exp(s z_u): the lives lie well within the log-normal spread
    CHECK(a.failure_times[u] > std::log(2.0) / 0.01 * std::exp(-4 * 0.25));
    CHECK(a.failure_times[u] < std::log(2.0) / 0.01 * std::exp(4 * 0.25));
    CHECK(unit.time(1) - unit.time(0) == options.inspection_interval);
    // more friction and more eccentricity make α more impulsive: kurtosis grows by > 30 % over the life
    CHECK(unit.features(unit.rows() - 1, kurtosis) > 1.3 * unit.features(0, kurtosis));
  }
  CHECK(a.failure_times[0] != a.failure_times[1]);
  CHECK_THROWS_WITH(phm::fleet::simulate_run_to_failure({.tau_nominal = 0.06, .tau_failure = 0.03}),
                    Catch::Contains("tau_nominal < tau_failure"));
}

TEST_CASE("physics fleet: RUL predicted against the exactly known failure ages", "[fleet][physics]") {
  // Train on 8 simulated units, predict 6 other units (another seed) cut at 50 % and 80 % of their life.
  const auto train = phm::fleet::simulate_run_to_failure({.units = 8, .seed = 11});
  const auto test = phm::fleet::simulate_run_to_failure({.units = 6, .seed = 12});
  // The physically motivated indicator: kurtosis of α (friction and eccentricity make α impulsive),
  // tracked by the particle filter. (On this fleet the fused indicator does worse than the constant
  // guess below; see docs/fleet.md §3.)
  phm::prognostics::RulEstimatorOptions options;
  options.samples = 500;
  options.indicator = phm::prognostics::IndicatorKind::feature;
  options.indicator_feature = "alpha_kurtosis";
  options.model = phm::prognostics::ModelKind::particle_filter;
  const auto est = phm::prognostics::RulEstimator::fit(train.fleet, options);
  std::vector<double> pred, truth, lower, upper;
  for (std::size_t u = 0; u < test.fleet.units.size(); ++u) {
    const auto& unit = test.fleet.units[u];
    for (const double f : {0.5, 0.8}) {
      const auto rows = static_cast<phm::Index>(std::lround(f * static_cast<double>(unit.rows())));
      const auto cut = unit.prefix(rows);
      const auto p = est.predict(cut, 0.9);
      pred.push_back(p.rul), lower.push_back(p.lower), upper.push_back(p.upper);
      truth.push_back(test.failure_times[u] - cut.last_time());  // exact
    }
  }
  const auto map = [](const std::vector<double>& v) {
    return Eigen::Map<const phm::Vector>(v.data(), static_cast<phm::Index>(v.size()));
  };
  const double score = phm::prognostics::phm2012_score(map(pred), map(truth));
  const double coverage = phm::prognostics::interval_coverage(map(lower), map(upper), map(truth));
  const double mae = (map(pred) - map(truth)).cwiseAbs().mean();
  INFO("score " << score << ", coverage " << coverage << ", MAE " << mae << " h, model "
                << phm::prognostics::to_string(est.model()));
  // The constant guess "median training life − age" is the bar to clear: the indicator must add information.
  std::vector<double> lives(train.failure_times);
  std::sort(lives.begin(), lives.end());
  const double median_life = 0.5 * (lives[3] + lives[4]);
  std::vector<double> naive;
  std::size_t k = 0;
  for (std::size_t u = 0; u < test.fleet.units.size(); ++u)
    for (int c = 0; c < 2; ++c, ++k) naive.push_back(std::max(0.0, median_life - (test.failure_times[u] - truth[k])));
  const double naive_mae = (map(naive) - map(truth)).cwiseAbs().mean();
  INFO("naive MAE " << naive_mae << " h");
  // measured (seed 11/12): MAE 6.0 h vs 7.4 h naive, score 0.45, coverage 10/12
  CHECK(mae < 0.9 * naive_mae);
  CHECK(score > 0.3);
  CHECK(coverage >= 0.75);
}
