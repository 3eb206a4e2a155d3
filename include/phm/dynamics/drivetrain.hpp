// The physical model of phm::dynamics (paper §3.1, Fig. 2b; the reference scenario of docs/dynamics.md §3):
//
//   torque source τ_drive(t) → motor inertia Jm ─ bearing friction (to the housing)
//                             → spring–damper (c, d) → load inertia JL ← disturbance τ_d(t)
//
// with Modelica Standard Library semantics (docs/dynamics.md §1). A rigid variant (one inertia
// Jm + JL with the friction, the drive and the disturbance on it; no spring) is selected by
// `Drivetrain::rigid`, so that simple cases with closed-form answers can be simulated.
// All quantities SI: angles [rad], speeds [rad/s], torques [N·m], inertias [kg·m²], time [s].
#ifndef PHM_DYNAMICS_DRIVETRAIN_HPP
#define PHM_DYNAMICS_DRIVETRAIN_HPP

#include <phm/dynamics/sources.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace phm::dynamics {

/// The continuous state of the drivetrain. In the rigid variant load == motor.
struct DrivetrainState {
  double motor_phi = 0;    ///< motor angle φm [rad]
  double motor_omega = 0;  ///< motor speed ωm [rad/s]
  double load_phi = 0;     ///< load angle φL [rad]
  double load_omega = 0;   ///< load speed ωL [rad/s]
};

/// A time table of (t [s], value) rows: linear between rows, constant outside.
using TimeTable = std::vector<std::array<double, 2>>;

// ---- Friction ----------------------------------------------------------------------

/// Which friction law the bearing uses.
enum class FrictionLaw {
  stick_slip,   ///< MSL BearingFriction: true stuck/forward/backward state machine with events (default)
  regularized,  ///< APPROXIMATION: τ = T(|ω|)·tanh(ω/ω_ε); no sticking, no events, stiff for small ω_ε
};

/// State of the bearing's friction state machine (MSL `mode`: Backward −1, Stuck 0, Forward 1).
enum class FrictionMode : int { backward = -1, stuck = 0, forward = 1 };

/**
 * @brief MSL `Rotational.Components.BearingFriction` between the motor and the housing.
 *
 * Sliding torque T(w) for w >= 0 from the table `tau_pos` (rows (w [rad/s], τ [N·m]), linear
 * interpolation, extrapolation through the last two points, a single row = constant Coulomb
 * torque), mirrored for w < 0. Breakaway (maximum static) torque peak·T(0). The whole
 * characteristic is multiplied by the time factor `tau_scale(t)` (empty table = 1), which
 * lets the bearing degrade during one run (run-to-failure trajectories).
 */
struct BearingFriction {
  TimeTable tau_pos = {{0.0, 0.03}};        ///< rows (w [rad/s], τ [N·m]); first w = 0; M0: [[0, 0.03]] (docs/dynamics.md §3)
  double peak = 1;                          ///< breakaway factor, >= 1 (MSL default 1)
  FrictionLaw law = FrictionLaw::stick_slip;
  double regularization_speed = 1e-4;       ///< ω_ε [rad/s] of the regularized law only
  TimeTable tau_scale;                      ///< rows (t [s], factor >= 0); empty = 1

  /// Sliding torque T(w) of the table (before the time factor), w >= 0 normally.
  [[nodiscard]] double sliding_torque(double w) const noexcept {
    if (tau_pos.size() == 1) return tau_pos.front()[1];
    std::size_t hi = 1;
    while (hi + 1 < tau_pos.size() && tau_pos[hi][0] < w) ++hi;
    const auto& p = tau_pos[hi - 1];
    const auto& q = tau_pos[hi];
    return p[1] + (q[1] - p[1]) * (w - p[0]) / (q[0] - p[0]);
  }
  /// Time factor at t (1 when `tau_scale` is empty).
  [[nodiscard]] double scale(double t) const noexcept { return interpolate_time_table(tau_scale, t, 1.0); }
};

// ---- Drive ---------------------------------------------------------------------------

enum class DriveKind { trapezoid, sine, constant, custom };

/**
 * @brief The motor torque source (MSL `Sources.Torque` driven by a signal block).
 *
 * τ_drive(t) = scale·base(t) + ripple_amplitude·sin(2π·ripple_frequency·t), where base is the
 * selected block. `scale` < 1 models a torque-margin reduction of the drive unit and the
 * ripple term its torque ripple (FMEA row "Drive unit", Table 1).
 */
struct Drive {
  DriveKind kind = DriveKind::trapezoid;
  Trapezoid<double> trapezoid = paper_trapezoid<double>();  ///< paper §3.2 values
  Sine<double> sine{};
  double constant = 0;                          ///< [N·m]
  std::function<double(double)> custom;        ///< t -> torque [N·m], kind == custom
  std::vector<double> custom_kinks;             ///< known kink times of `custom` [s], increasing
  double scale = 1;                             ///< torque-margin factor, >= 0
  double ripple_amplitude = 0;                  ///< [N·m]
  double ripple_frequency = 50;                 ///< [Hz], > 0 (our choice; only used when ripple_amplitude != 0)

  [[nodiscard]] double base(double t) const {
    switch (kind) {
      case DriveKind::trapezoid: return trapezoid(t);
      case DriveKind::sine: return sine(t);
      case DriveKind::constant: return constant;
      case DriveKind::custom: return custom(t);
    }
    return 0;
  }
  [[nodiscard]] double operator()(double t) const {
    double y = scale * base(t);
    if (ripple_amplitude != 0) y += ripple_amplitude * std::sin(2 * std::numbers::pi * ripple_frequency * t);
    return y;
  }
  /// Next kink strictly after `after` (+inf if none).
  [[nodiscard]] double next_kink(double after) const noexcept {
    switch (kind) {
      case DriveKind::trapezoid: return trapezoid.next_kink(after);
      case DriveKind::sine: return sine.next_kink(after);
      case DriveKind::constant: return detail::infinity<double>();
      case DriveKind::custom: {
        const double a = detail::after_with_slack(after);
        for (const double k : custom_kinks)
          if (k > a) return k;
        return detail::infinity<double>();
      }
    }
    return detail::infinity<double>();
  }
};

// ---- Disturbance ---------------------------------------------------------------------

enum class DisturbanceKind {
  none,        ///< A = 0
  constant,    ///< A = amplitude (paper M5, M6)
  exp_growth,  ///< A = A0·exp(k·(t − t0)) for t >= t0, 0 before (paper Eq. (1), MSL ExpSine; M7–M9)
  schedule,    ///< A(t) from a time table (linear or piecewise growth laws, run-to-failure)
  custom,      ///< any user callable (t, state) -> torque [N·m]
};

/**
 * @brief Eccentric (shaft misalignment) disturbance torque on the load:
 * τ_d(t) = A(t)·sin(2π·f_d·t + phase), f_d and phase from the Drivetrain (10 Hz, 0: our choice, the paper is silent).
 * With f_d·t0 an integer (10 Hz, 3 s) this equals MSL ExpSine, whose phase is referred to t0.
 */
struct Disturbance {
  DisturbanceKind kind = DisturbanceKind::none;
  double amplitude = 0;              ///< constant amplitude [N·m]
  double initial_amplitude = 0.002;  ///< A0 [N·m] (paper)
  double growth_rate = 0.161;        ///< k [1/s] (paper)
  double start_time = 3;             ///< t0 [s] (paper)
  TimeTable schedule;                ///< rows (t [s], A [N·m]) for kind == schedule
  std::function<double(double, const DrivetrainState&)> custom;  ///< full torque for kind == custom

  /// A(t) [N·m] (not defined for kind == custom).
  [[nodiscard]] double amplitude_at(double t) const noexcept {
    switch (kind) {
      case DisturbanceKind::none: return 0;
      case DisturbanceKind::constant: return amplitude;
      case DisturbanceKind::exp_growth: return t < start_time ? 0.0 : initial_amplitude * std::exp(growth_rate * (t - start_time));
      case DisturbanceKind::schedule: return interpolate_time_table(schedule, t, 0.0);
      case DisturbanceKind::custom: return 0;
    }
    return 0;
  }
  [[nodiscard]] double next_kink(double after) const noexcept {
    if (kind == DisturbanceKind::exp_growth)
      return detail::after_with_slack(after) < start_time ? start_time : detail::infinity<double>();
    if (kind == DisturbanceKind::schedule) return time_table_next_kink(schedule, after);
    return detail::infinity<double>();
  }
};

// ---- Drivetrain ------------------------------------------------------------------------

/// Parameters of the whole model; the defaults are the reference scenario (docs/dynamics.md §3) with mode M0.
struct Drivetrain {
  double motor_inertia = 8e-4;      ///< Jm [kg·m²] (paper)
  double load_inertia = 2e-2;       ///< JL [kg·m²] (paper)
  double stiffness = 50;            ///< c [N·m/rad] (our choice, paper silent; docs/dynamics.md §3)
  double damping = 0.02;            ///< d [N·m·s/rad] (our choice, paper silent; docs/dynamics.md §3)
  double spring_offset = 0;         ///< unstretched angle φ_rel0 [rad] (MSL default 0)
  bool rigid = false;               ///< true: one inertia Jm + JL, no spring–damper
  BearingFriction friction{};
  Drive drive{};
  Disturbance disturbance{};
  double disturbance_frequency = 10;  ///< f_d [Hz] (our choice, paper silent; docs/dynamics.md §3)
  double disturbance_phase = 0;       ///< [rad]

  /// τ_d(t, x) [N·m].
  [[nodiscard]] double disturbance_torque(double t, const DrivetrainState& x) const {
    if (disturbance.kind == DisturbanceKind::custom) return disturbance.custom(t, x);
    if (disturbance.kind == DisturbanceKind::none) return 0;
    return disturbance.amplitude_at(t) *
           std::sin(2 * std::numbers::pi * disturbance_frequency * t + disturbance_phase);
  }
  /// Earliest kink of any time-dependent input strictly after `after`.
  [[nodiscard]] double next_kink(double after) const noexcept {
    return std::min({drive.next_kink(after), disturbance.next_kink(after),
                     time_table_next_kink(friction.tau_scale, after)});
  }
};

/// Reject bad parameters with phm::invalid_argument "<path>.<key>: <problem>, got <value>"
/// (e.g. "drivetrain.motor_inertia: must be positive, got -1"): non-positive inertias,
/// negative c or d, NaN/Inf anywhere, peak < 1, bad tables, a trapezoid with period <= 0 or
/// shorter than rising + width + falling, a custom kind without a callable, ...
void validate(const Drivetrain& drivetrain, std::string_view path = "drivetrain");
void validate(const BearingFriction& friction, std::string_view path);
void validate(const Drive& drive, std::string_view path);
void validate(const Disturbance& disturbance, std::string_view path);
void validate(const Trapezoid<double>& trapezoid, std::string_view path);
/// A time table: finite values, strictly increasing times; `min_value` bounds the values.
void validate_time_table(const TimeTable& table, std::string_view path, double min_value);

[[nodiscard]] std::string_view to_string(FrictionLaw law) noexcept;
[[nodiscard]] std::string_view to_string(DriveKind kind) noexcept;
[[nodiscard]] std::string_view to_string(DisturbanceKind kind) noexcept;

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_DRIVETRAIN_HPP
