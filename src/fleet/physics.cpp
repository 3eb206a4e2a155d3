// phm::fleet physics-aided run-to-failure fleet (docs/fleet.md §Physics-aided): a wearing bearing
// in the phm::dynamics drivetrain, inspected at intervals, with an exactly known failure time.
#include <phm/dynamics.hpp>
#include <phm/fleet/physics.hpp>
#include <phm/fleet/snapshots.hpp>

#include <cmath>

namespace phm::fleet {

namespace {

void check(const PhysicsFleetOptions& o) {
  constexpr const char* w = "phm::fleet::simulate_run_to_failure";
  PHM_CHECK(o.units >= 1, w, "units must be >= 1");
  PHM_CHECK(o.growth_rate > 0 && std::isfinite(o.growth_rate), w, "growth_rate must be positive, got ", o.growth_rate);
  PHM_CHECK(o.growth_spread >= 0 && std::isfinite(o.growth_spread), w, "growth_spread must be >= 0");
  PHM_CHECK(o.tau_nominal > 0 && o.tau_failure > o.tau_nominal, w, "need 0 < tau_nominal < tau_failure, got ",
            o.tau_nominal, " and ", o.tau_failure);
  PHM_CHECK(o.disturbance_gain >= 0, w, "disturbance_gain must be >= 0");
  PHM_CHECK(o.inspection_interval > 0, w, "inspection_interval must be positive");
  PHM_CHECK(o.snapshot_duration > 0 && o.sample_rate > 0, w, "snapshot_duration and sample_rate must be positive");
  PHM_CHECK(o.noise >= 0, w, "noise must be >= 0");
}

/// Features of α from one inspection of a drivetrain with wear w (τ_b and A frozen during it).
Vector inspect(const PhysicsFleetOptions& o, double wear, Rng& rng) {
  dynamics::Drivetrain d;
  d.friction.tau_pos = {{0.0, o.tau_nominal * (1.0 + wear)}};
  d.disturbance.kind = dynamics::DisturbanceKind::constant;
  d.disturbance.amplitude = o.disturbance_gain * wear;
  const auto run = dynamics::simulate(d, {.duration = o.snapshot_duration, .sample_rate = o.sample_rate});
  Vector alpha = run.alpha;
  for (Index i = 0; i < alpha.size(); ++i) alpha(i) += o.noise * standard_normal(rng);
  return snapshot_features(alpha);
}

}  // namespace

PhysicsFleet simulate_run_to_failure(const PhysicsFleetOptions& o) {
  check(o);
  PhysicsFleet out;
  for (const auto& f : snapshot_feature_names()) out.fleet.feature_names.push_back("alpha_" + f);
  const double log_ratio = std::log(o.tau_failure / o.tau_nominal);
  for (std::size_t u = 0; u < o.units; ++u) {
    Rng rng(derive_seed(o.seed, u));
    const double b = o.growth_rate * std::exp(o.growth_spread * standard_normal(rng));
    const double life = log_ratio / b;  // τ0·exp(b T) = τ_f
    std::vector<double> ages;
    for (double t = 0.0; t < life - 1e-9 * life; t += o.inspection_interval) ages.push_back(t);
    ages.push_back(life);
    prognostics::UnitHistory unit;
    unit.name = "sim" + std::to_string(u + 1);
    unit.time.resize(static_cast<Index>(ages.size()));
    unit.features.resize(unit.time.size(), static_cast<Index>(out.fleet.feature_names.size()));
    for (std::size_t k = 0; k < ages.size(); ++k) {
      const auto r = static_cast<Index>(k);
      unit.time(r) = ages[k];
      unit.features.row(r) = inspect(o, std::expm1(b * ages[k]), rng).transpose();
    }
    out.failure_times.push_back(life);
    out.fleet.units.push_back(std::move(unit));
  }
  return out;
}

}  // namespace phm::fleet
