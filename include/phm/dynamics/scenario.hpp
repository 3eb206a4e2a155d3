// Scenario generation (paper §3.3 "Dataset construction"; the reference scenario of docs/dynamics.md §3): every
// mode of a table is simulated for `duration` seconds at `sample_rate`, the start-up
// transient is dropped, and seeded measurement noise is added to α. Modes run in parallel
// threads; each mode's random streams come from derive_seed(seed, mode_index), so the
// output is identical for any thread count.
#ifndef PHM_DYNAMICS_SCENARIO_HPP
#define PHM_DYNAMICS_SCENARIO_HPP

#include <phm/core.hpp>
#include <phm/dynamics/modes.hpp>
#include <phm/dynamics/simulate.hpp>
#include <phm/io.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace phm::dynamics {

/// Options of a scenario run; defaults are the reference scenario (docs/dynamics.md §3).
struct ScenarioOptions {
  double duration = 20;               ///< simulated time per mode [s]
  double sample_rate = 1000;          ///< fs [Hz]
  double transient = 1;               ///< start-up time dropped from the records [s]
  double alpha_noise = 1.0;           ///< σ of the white Gaussian noise on α [rad/s²] (our choice; docs/dynamics.md §3); 0 = exact
  double friction_jitter = 0;         ///< relative σ of a per-drive-period factor on τb (0 = off)
  std::uint64_t seed = default_seed;  ///< 42
  unsigned threads = 0;               ///< worker threads; 0 = hardware concurrency
  IntegratorOptions integrator{};
};

/// One mode's record. Signals start at the first grid time >= transient.
struct ModeRecord {
  std::string name;
  bool healthy = false;
  std::size_t mode_index = 0;       ///< position in the mode table (seed stream)
  Vector t;                         ///< [s], uniform, t_k = k/fs
  Vector phi, omega;                ///< load angle [rad] and speed [rad/s] (noise-free)
  Vector alpha;                     ///< measured load acceleration [rad/s²]: clean + bias + noise
  Vector alpha_clean;               ///< model output [rad/s²]
  Vector motor_phi, motor_omega, motor_alpha;
  Vector drive_torque, friction_torque, disturbance_torque, friction_mode;
  IntegrationStats stats;
};

/// Simulate one mode as run_scenario() does for the mode at `mode_index`.
[[nodiscard]] ModeRecord simulate_mode(const Drivetrain& base, const Mode& mode, std::size_t mode_index,
                                       const ScenarioOptions& options = {});

/// Simulate every mode (in parallel). `progress("simulate", done, total)` is called from the
/// calling thread after each finished mode.
[[nodiscard]] std::vector<ModeRecord> run_scenario(const Drivetrain& base, const std::vector<Mode>& modes,
                                                   const ScenarioOptions& options = {},
                                                   const ProgressCallback& progress = {});

void validate(const ScenarioOptions& options, std::string_view path = "scenario");

/// The record as a CSV table with the columns t, phi, omega, alpha, alpha_clean, motor_phi,
/// motor_omega, motor_alpha, drive_torque, friction_torque, disturbance_torque, friction_mode
/// (the layout `phm simulate` writes).
[[nodiscard]] io::Table to_table(const ModeRecord& record);

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_SCENARIO_HPP
