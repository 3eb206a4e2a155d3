// Degradation modes (paper Table 2) and the FMEA (paper Table 1) as data.
// A Mode says how one scenario differs from the base drivetrain; apply_mode() turns the
// pair into the Drivetrain that is simulated, and the sensor-chain fields act on the
// measured α in the scenario stage (scenario.hpp).
#ifndef PHM_DYNAMICS_MODES_HPP
#define PHM_DYNAMICS_MODES_HPP

#include <phm/dynamics/drivetrain.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace phm::dynamics {

/**
 * @brief One degradation mode: a row of Table 2, extended to all four FMEA rows.
 *
 * Bearing: `bearing_tau` is the Coulomb sliding torque τb = T(0); the base friction table is
 * scaled so that T(0) = τb (for the paper's pure Coulomb table it becomes [[0, τb]]). A
 * non-empty `bearing_tau_schedule` makes τb a function of time (run-to-failure).
 * Shaft: `disturbance` is the amplitude law A(t) of τ_d = A(t)·sin(2π f_d t).
 * Drive unit: `drive_scale` (torque margin) and `ripple_amplitude` / `ripple_frequency`.
 * Sensor chain: `alpha_bias` and noise σ(t) = σ·noise_scale·(1 + noise_growth·t) on α.
 */
struct Mode {
  std::string name = "M0";
  bool healthy = false;            ///< part of the healthy training set (paper: M0–M2)
  double bearing_tau = 0.03;       ///< τb [N·m]
  TimeTable bearing_tau_schedule;  ///< rows (t [s], τb [N·m]); overrides bearing_tau when non-empty
  Disturbance disturbance{};       ///< shaft misalignment amplitude law
  double drive_scale = 1;          ///< torque-margin factor of the drive (1 = nominal)
  double ripple_amplitude = 0;     ///< drive torque ripple [N·m]
  double ripple_frequency = 50;    ///< ripple frequency [Hz] (our choice)
  double alpha_bias = 0;           ///< measurement bias on α [rad/s²]
  double noise_scale = 1;          ///< factor on the scenario's α noise σ
  double noise_growth = 0;         ///< relative growth of the noise σ per second [1/s]
};

/// Table 2 of the paper: M0 (0.030, 0), M1 (0.033, 0), M2 (0.036, 0), M3 (0.039, 0),
/// M4 (0.042, 0), M5 (0.036, 0.004), M6 (0.039, 0.006), M7 (0.042, exp), M8 (0.050, exp),
/// M9 (0.060, exp) with exp = 0.002·exp(0.161 (t − 3)) for t >= 3 s; M0–M2 healthy.
[[nodiscard]] std::vector<Mode> paper_modes();

/// The drivetrain `base` with the mode's bearing, shaft and drive-unit parameters applied.
/// @throws phm::invalid_argument for bad mode values (message "mode <name>.<key>: ...").
[[nodiscard]] Drivetrain apply_mode(const Drivetrain& base, const Mode& mode);

/// The mode called `name`. @throws phm::invalid_argument listing the known names.
[[nodiscard]] const Mode& find_mode(const std::vector<Mode>& modes, std::string_view name);

void validate(const Mode& mode, std::string_view path);
/// Every mode valid and the names unique and non-empty.
void validate(const std::vector<Mode>& modes, std::string_view path = "modes");

/// A row of the paper's FMEA (Table 1) and the simulator parameters that represent it.
struct FmeaRow {
  std::string component;
  std::string failure_mode;
  std::string effects;
  std::string factors;
  std::vector<std::string> parameters;  ///< Mode fields that realize this failure mode
};

/// Table 1 of the paper: bearing → bearing_tau (+ schedule); shaft → disturbance; drive unit →
/// drive_scale, ripple_*; sensor chain → alpha_bias, noise_scale, noise_growth.
[[nodiscard]] std::vector<FmeaRow> fmea_table();

/// A mode for one FMEA row at a relative `severity` in [0, 1] (0 = M0, 1 = a level comparable
/// to M9 / a 30 % drive degradation): our mapping, documented in docs/dynamics.md.
/// `component` is "bearing", "shaft", "drive_unit" or "sensor_chain".
[[nodiscard]] Mode fmea_mode(std::string_view component, double severity, std::string name = {});

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_MODES_HPP
