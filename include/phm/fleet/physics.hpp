// phm::fleet — a simulated run-to-failure fleet with exactly known failure times: the drivetrain of
// phm::dynamics inspected at intervals while its bearing wears. See docs/fleet.md §Physics-aided.
#ifndef PHM_FLEET_PHYSICS_HPP
#define PHM_FLEET_PHYSICS_HPP

#include <phm/core.hpp>
#include <phm/prognostics/fleet.hpp>

#include <cstdint>
#include <vector>

namespace phm::fleet {

/**
 * @brief A fleet of drivetrains whose bearing wears until a failure criterion.
 *
 * Two time scales: the service age t (hours, the fleet's time unit) and the seconds of motion
 * simulated at each inspection. Unit u wears as w_u(t) = exp(b_u t) − 1 with b_u = b·exp(s·z_u),
 * z_u ~ N(0, 1); its bearing Coulomb torque is τ_b(t) = τ0·(1 + w_u(t)) and its eccentric disturbance
 * amplitude A(t) = k_d·w_u(t). It fails when τ_b reaches τ_f, i.e. exactly at
 * T_u = ln(τ_f / τ0) / b_u. Inspections happen at k·Δ for k·Δ < T_u and at T_u itself; each runs
 * phm::dynamics::simulate for `snapshot_duration` s of the reference trapezoid cycle with τ_b and A
 * frozen at the inspection age, adds N(0, σ²) noise to the load acceleration α and takes
 * snapshot_features() of α (names `alpha_<feature>`).
 */
struct PhysicsFleetOptions {
  std::size_t units = 6;
  double growth_rate = 0.01;        ///< b [1/h]: median wear-rate (τ_f/τ0 = 2 → median life ln 2 / b ≈ 69 h)
  double growth_spread = 0.25;      ///< s: log-normal spread of b between units
  double tau_nominal = 0.03;        ///< τ0 [N·m], the paper's healthy bearing (mode M0)
  double tau_failure = 0.06;        ///< τ_f [N·m], the paper's most degraded bearing (mode M9)
  double disturbance_gain = 0.004;  ///< k_d [N·m per unit wear]
  double inspection_interval = 2.0; ///< Δ [h]
  double snapshot_duration = 0.8;   ///< simulated motion per inspection [s] (two 0.4 s trapezoid cycles)
  double sample_rate = 1000.0;      ///< fs of α [Hz] (the paper's)
  double noise = 0.5;               ///< σ of the α measurement noise [rad/s²]
  std::uint64_t seed = default_seed;
};

struct PhysicsFleet {
  prognostics::Fleet fleet;           ///< complete units: the last time of each is its failure time
  std::vector<double> failure_times;  ///< T_u [h], exact
};

/// Simulate the fleet (units in parallel would change nothing: each unit draws from derive_seed(seed, u)).
/// @throws phm::invalid_argument on non-positive rates, intervals or durations, or τ_f <= τ0.
[[nodiscard]] PhysicsFleet simulate_run_to_failure(const PhysicsFleetOptions& options = {});

}  // namespace phm::fleet

#endif  // PHM_FLEET_PHYSICS_HPP
