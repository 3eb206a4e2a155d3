// Table 2 and Table 1 of the paper as data, and how a mode modifies the drivetrain.
#include <phm/dynamics/modes.hpp>

#include <phm/core.hpp>

#include <cmath>
#include <set>

namespace phm::dynamics {

namespace {
Mode row(const char* name, bool healthy, double tau, DisturbanceKind kind, double amplitude) {
  Mode m;
  m.name = name;
  m.healthy = healthy;
  m.bearing_tau = tau;
  m.disturbance.kind = kind;
  m.disturbance.amplitude = amplitude;
  return m;  // exp_growth keeps the paper's A0 = 0.002, k = 0.161, t0 = 3 (Disturbance defaults)
}
}  // namespace

std::vector<Mode> paper_modes() {
  using K = DisturbanceKind;
  return {row("M0", true, 0.030, K::none, 0),     row("M1", true, 0.033, K::none, 0),
          row("M2", true, 0.036, K::none, 0),     row("M3", false, 0.039, K::none, 0),
          row("M4", false, 0.042, K::none, 0),    row("M5", false, 0.036, K::constant, 0.004),
          row("M6", false, 0.039, K::constant, 0.006), row("M7", false, 0.042, K::exp_growth, 0),
          row("M8", false, 0.050, K::exp_growth, 0),   row("M9", false, 0.060, K::exp_growth, 0)};
}

void validate(const std::vector<Mode>& modes, std::string_view path) {
  if (modes.empty()) phm::detail::raise<invalid_argument>(path, ": the mode table is empty");
  std::set<std::string> names;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    validate(modes[i], std::string(path) + "[" + std::to_string(i) + "]");
    if (!names.insert(modes[i].name).second)
      phm::detail::raise<invalid_argument>(path, "[", i, "].name: duplicate mode name \"", modes[i].name, "\"");
  }
}

Drivetrain apply_mode(const Drivetrain& base, const Mode& mode) {
  validate(mode, "mode " + mode.name);
  Drivetrain d = base;
  const double t0 = base.friction.sliding_torque(0.0);
  // Scale the base characteristic so that T(0) = τb (or = 1 when a schedule supplies τb(t)).
  const double target = mode.bearing_tau_schedule.empty() ? mode.bearing_tau : 1.0;
  if (t0 > 0) {
    for (auto& r : d.friction.tau_pos) r[1] *= target / t0;
  } else {
    d.friction.tau_pos = {{0.0, target}};
  }
  if (!mode.bearing_tau_schedule.empty()) d.friction.tau_scale = mode.bearing_tau_schedule;
  d.disturbance = mode.disturbance;
  d.drive.scale = base.drive.scale * mode.drive_scale;
  if (mode.ripple_amplitude != 0) {
    d.drive.ripple_amplitude = mode.ripple_amplitude;
    d.drive.ripple_frequency = mode.ripple_frequency;
  }
  return d;
}

const Mode& find_mode(const std::vector<Mode>& modes, std::string_view name) {
  std::string known;
  for (const auto& m : modes) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  phm::detail::raise<invalid_argument>("phm::dynamics::find_mode: unknown mode \"", name, "\" (known: ", known, ")");
}

std::vector<FmeaRow> fmea_table() {
  return {
      {"Bearing", "Degradation (friction increase)", "Increased vibration; reduced repeatability/accuracy",
       "Wear; thermal/mechanical fatigue", {"bearing_tau", "bearing_tau_schedule"}},
      {"Shaft", "Misalignment; eccentricity", "Periodic vibration growth; reduced positioning accuracy",
       "Assembly tolerance drift; deformation", {"disturbance"}},
      {"Drive unit (motor/driver)", "Torque margin reduction; ripple increase", "Slower settling; cycle time drift",
       "Thermal aging; parameter drift", {"drive_scale", "ripple_amplitude", "ripple_frequency"}},
      {"Sensor chain", "Measurement bias; noise increase", "False alarms; unstable health indicator",
       "Electrical noise; mounting looseness", {"alpha_bias", "noise_scale", "noise_growth"}},
  };
}

Mode fmea_mode(std::string_view component, double severity, std::string name) {
  if (!std::isfinite(severity) || severity < 0 || severity > 1)
    phm::detail::raise<invalid_argument>("phm::dynamics::fmea_mode: severity must be in [0, 1], got ", severity);
  Mode m;  // M0 baseline
  m.name = name.empty() ? std::string(component) + "_" + std::to_string(severity) : std::move(name);
  m.healthy = severity == 0;
  if (component == "bearing") {
    m.bearing_tau = 0.03 * (1 + severity);  // 0.030 -> 0.060 N·m (M0 -> M9)
  } else if (component == "shaft") {
    m.disturbance.kind = DisturbanceKind::constant;
    m.disturbance.amplitude = 0.006 * severity;  // up to M6's level
  } else if (component == "drive_unit") {
    m.drive_scale = 1 - 0.3 * severity;        // 30 % margin loss = "failure" (paper §3.3 stages)
    m.ripple_amplitude = 0.0125 * severity;    // up to 10 % of the 0.125 N·m plateau
  } else if (component == "sensor_chain") {
    m.alpha_bias = 1.0 * severity;             // [rad/s²]
    m.noise_growth = 0.1 * severity;           // σ grows by up to 10 %/s
  } else {
    phm::detail::raise<invalid_argument>("phm::dynamics::fmea_mode: unknown component \"", component,
                                    "\" (known: bearing, shaft, drive_unit, sensor_chain)");
  }
  return m;
}

}  // namespace phm::dynamics
