// Event-driven integration of the drivetrain with Boost.Odeint (docs/dynamics.md §2).
//
// Between events the friction mode is frozen and the smooth ODE is integrated with the
// Dormand–Prince 5(4) stepper with dense output (odeint runge_kutta_dopri5 through
// make_dense_output), stepping manually. After every step the event function of the active
// mode is checked at both ends; a sign change is located on the dense output (TOMS 748) and
// the integration is restarted there with the new mode. Known kink times of the inputs
// (trapezoid corners, disturbance start, table breakpoints) are hit exactly by shortening
// the step. The observer samples the exact uniform grid t_k = k/fs from the dense output.
#ifndef PHM_DYNAMICS_SIMULATE_HPP
#define PHM_DYNAMICS_SIMULATE_HPP

#include <phm/core.hpp>
#include <phm/dynamics/drivetrain.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace phm::dynamics {

/// Settings of the adaptive integrator. Defaults: tight enough that the sampled α agrees
/// with a 100× tighter run to ~1e-6 rad/s² (see tests), fast enough for the 0.5 s budget.
struct IntegratorOptions {
  double abs_tol = 1e-10;      ///< absolute error tolerance per step (states in rad, rad/s)
  double rel_tol = 1e-8;       ///< relative error tolerance per step
  double max_step = 1e-3;      ///< largest step [s] (so a zero crossing cannot be stepped over twice)
  double initial_step = 1e-5;  ///< first step after a (re)start [s]
  double event_tol = 1e-13;    ///< width of the bracket of a located event time [s]
  std::size_t max_steps = 20'000'000;  ///< step limit: exceeding it ends the run with Status::step_limit
  bool track_energy = false;   ///< also integrate input work, friction and damper losses
  /// > 0: FIXED-STEP mode, Dormand–Prince 5 with this step [s] and no error control (the
  /// tolerances are ignored); events and kinks are still located/hit exactly. 0 = adaptive (default).
  double fixed_step = 0;
};

/// How a run ended. Numerical outcomes are reported here, never thrown.
enum class Status {
  ok,            ///< reached the end time
  step_limit,    ///< IntegratorOptions::max_steps exceeded; the trajectory is truncated
  step_failure,  ///< the step-size control failed (odeint gave up after 500 rejections) or a step
                 ///< produced a non-finite state (an input that overflows); truncated
  chattering,    ///< too many events at one instant (a Zeno-like situation); truncated
  event_failure, ///< an event could not be located (the root finder failed); truncated
};
[[nodiscard]] std::string_view to_string(Status status) noexcept;

/// A friction mode switch (a state event).
struct Event {
  double time = 0;                             ///< located event time [s]
  FrictionMode from = FrictionMode::stuck;
  FrictionMode to = FrictionMode::stuck;
};

/// Integration statistics.
struct IntegrationStats {
  Status status = Status::ok;
  std::size_t steps = 0;            ///< accepted steps
  std::size_t rhs_evaluations = 0;  ///< force evaluations: RHS calls (incl. rejected steps), root finding, sampling
  std::size_t events = 0;           ///< friction mode switches (state events)
  std::size_t time_events = 0;      ///< stops at input kinks
  double end_time = 0;              ///< time reached [s]
};

/// What simulate() samples; all vectors have one entry per grid time.
struct Trajectory {
  Vector t;                   ///< t_k = k / sample_rate [s]
  Vector phi, omega, alpha;   ///< load angle [rad], speed [rad/s], acceleration [rad/s²] (alpha from the RHS)
  Vector motor_phi, motor_omega, motor_alpha;  ///< motor side, same units
  Vector drive_torque;        ///< τ_drive [N·m]
  Vector spring_torque;       ///< τ_sd = c(φm − φL − φ_rel0) + d(ωm − ωL), torque on the load [N·m] (0 if rigid)
  Vector friction_torque;     ///< torque the bearing removes from the motor [N·m] (holding torque when stuck)
  Vector disturbance_torque;  ///< τ_d [N·m]
  Vector friction_mode;       ///< −1 backward, 0 stuck, +1 forward (regularized law: sign of ωm)
  Vector work;                ///< ∫ τ_drive ωm + τ_d ωL dt [J]   (track_energy only, else empty)
  Vector friction_loss;       ///< ∫ τ_f ωm dt [J]                 (track_energy only)
  Vector damper_loss;         ///< ∫ d (ωm − ωL)² dt [J]          (track_energy only)
  std::vector<Event> events;  ///< every friction mode switch
  IntegrationStats stats;
};

/// Time grid of a run: samples t_k = k / sample_rate for k = 0 .. round(duration·sample_rate) − 1.
struct SimulationOptions {
  double duration = 20;       ///< simulated time [s] (reference scenario)
  double sample_rate = 1000;  ///< observer rate fs [Hz] (reference scenario)
  IntegratorOptions integrator{};
  DrivetrainState initial{};  ///< initial state (MSL defaults: all 0)
};

/**
 * @brief Simulate the drivetrain from t = 0 and sample it on the uniform grid.
 *
 * Equations (stick_slip law; τ_sd = c(φm − φL − φ_rel0) + d(ωm − ωL), sa = τ_drive − τ_sd):
 *   Forward/Backward: Jm ω̇m = τ_drive − τ_sd ∓ s(t)·T(±ωm),   JL ω̇L = τ_sd + τ_d
 *   Stuck:            ω̇m = 0 (ωm = 0), friction torque = sa,   JL ω̇L = τ_sd + τ_d
 * Events: Forward ωm ↓ 0, Backward ωm ↑ 0 → ωm := 0 and then Forward if sa > peak·τ0,
 * Backward if sa < −peak·τ0, else Stuck; Stuck: |sa| ↑ peak·τ0 → slide in the direction of sa
 * with the sliding torque τ0 = s(t)·T(0). The rigid variant uses J = Jm + JL and sa = τ_drive + τ_d.
 * @throws phm::invalid_argument for bad parameters or options (message names the key).
 */
[[nodiscard]] Trajectory simulate(const Drivetrain& drivetrain, const SimulationOptions& options = {});

void validate(const IntegratorOptions& options, std::string_view path = "integrator");
void validate(const SimulationOptions& options, std::string_view path = "simulation");

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_SIMULATE_HPP
