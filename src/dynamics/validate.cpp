// Parameter validation of phm::dynamics: one message style everywhere,
// "<path>.<key>: <problem>, got <value>", so JSON errors and API errors read alike.
#include <phm/dynamics/simulate.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace phm::dynamics {

namespace {

std::string key(std::string_view path, std::string_view name) {
  std::string s(path);
  if (!name.empty()) {
    if (!s.empty()) s += '.';
    s += name;
  }
  return s;
}

void finite(double v, std::string_view path, std::string_view name) {
  if (!std::isfinite(v)) phm::detail::raise<invalid_argument>(key(path, name), ": must be finite, got ", v);
}
void positive(double v, std::string_view path, std::string_view name) {
  finite(v, path, name);
  if (!(v > 0)) phm::detail::raise<invalid_argument>(key(path, name), ": must be positive, got ", v);
}
void non_negative(double v, std::string_view path, std::string_view name) {
  finite(v, path, name);
  if (!(v >= 0)) phm::detail::raise<invalid_argument>(key(path, name), ": must be non-negative, got ", v);
}

}  // namespace

void validate_time_table(const TimeTable& table, std::string_view path, double min_value) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string row = std::string(path) + "[" + std::to_string(i) + "]";
    finite(table[i][0], row, "");
    finite(table[i][1], row, "");
    if (table[i][1] < min_value)
      phm::detail::raise<invalid_argument>(row, ": value must be >= ", min_value, ", got ", table[i][1]);
    if (i > 0 && !(table[i][0] > table[i - 1][0]))
      phm::detail::raise<invalid_argument>(row, ": times must be strictly increasing, got ", table[i][0], " after ",
                                      table[i - 1][0]);
  }
}

void validate(const Trapezoid<double>& tr, std::string_view path) {
  finite(tr.amplitude, path, "amplitude");
  non_negative(tr.rising, path, "rising");
  non_negative(tr.width, path, "width");
  non_negative(tr.falling, path, "falling");
  positive(tr.period, path, "period");
  finite(tr.offset, path, "offset");
  finite(tr.start_time, path, "start_time");
  if (tr.rising + tr.width + tr.falling > tr.period * (1 + 1e-12))
    phm::detail::raise<invalid_argument>(key(path, "period"), ": must be >= rising + width + falling = ",
                                    tr.rising + tr.width + tr.falling, ", got ", tr.period);
}

void validate(const BearingFriction& f, std::string_view path) {
  const std::string tp = key(path, "tau_pos");
  if (f.tau_pos.empty()) phm::detail::raise<invalid_argument>(tp, ": must have at least one row (w, tau), got none");
  for (std::size_t i = 0; i < f.tau_pos.size(); ++i) {
    const std::string row = tp + "[" + std::to_string(i) + "]";
    finite(f.tau_pos[i][0], row, "");
    finite(f.tau_pos[i][1], row, "");
    if (f.tau_pos[i][1] < 0) phm::detail::raise<invalid_argument>(row, ": torque must be non-negative, got ", f.tau_pos[i][1]);
    if (i > 0 && !(f.tau_pos[i][0] > f.tau_pos[i - 1][0]))
      phm::detail::raise<invalid_argument>(row, ": speeds must be strictly increasing, got ", f.tau_pos[i][0], " after ",
                                      f.tau_pos[i - 1][0]);
  }
  if (f.tau_pos.front()[0] != 0)
    phm::detail::raise<invalid_argument>(tp, ": the first row must be at speed 0, got ", f.tau_pos.front()[0]);
  finite(f.peak, path, "peak");
  if (!(f.peak >= 1)) phm::detail::raise<invalid_argument>(key(path, "peak"), ": must be >= 1, got ", f.peak);
  positive(f.regularization_speed, path, "regularization_speed");
  validate_time_table(f.tau_scale, key(path, "tau_scale"), 0.0);
}

void validate(const Drive& d, std::string_view path) {
  if (d.kind == DriveKind::trapezoid) validate(d.trapezoid, key(path, "trapezoid"));
  if (d.kind == DriveKind::sine) {
    const std::string sp = key(path, "sine");
    finite(d.sine.amplitude, sp, "amplitude");
    positive(d.sine.frequency, sp, "frequency");
    finite(d.sine.phase, sp, "phase");
    finite(d.sine.offset, sp, "offset");
    finite(d.sine.start_time, sp, "start_time");
  }
  if (d.kind == DriveKind::constant) finite(d.constant, path, "constant");
  if (d.kind == DriveKind::custom && !d.custom)
    phm::detail::raise<invalid_argument>(key(path, "custom"), ": kind is custom but no callable was given");
  non_negative(d.scale, path, "scale");
  finite(d.ripple_amplitude, path, "ripple_amplitude");
  positive(d.ripple_frequency, path, "ripple_frequency");
  for (const double k : d.custom_kinks) finite(k, path, "custom_kinks");
}

void validate(const Disturbance& d, std::string_view path) {
  finite(d.amplitude, path, "amplitude");
  finite(d.initial_amplitude, path, "A0");
  finite(d.growth_rate, path, "k");
  finite(d.start_time, path, "t0");
  validate_time_table(d.schedule, key(path, "schedule"), -std::numeric_limits<double>::infinity());
  if (d.kind == DisturbanceKind::schedule && d.schedule.empty())
    phm::detail::raise<invalid_argument>(key(path, "schedule"), ": kind is schedule but the table is empty");
  if (d.kind == DisturbanceKind::custom && !d.custom)
    phm::detail::raise<invalid_argument>(key(path, "custom"), ": kind is custom but no callable was given");
}

void validate(const Drivetrain& p, std::string_view path) {
  positive(p.motor_inertia, path, "motor_inertia");
  positive(p.load_inertia, path, "load_inertia");
  non_negative(p.stiffness, path, "stiffness");
  non_negative(p.damping, path, "damping");
  finite(p.spring_offset, path, "spring_offset");
  if (!p.rigid && !(p.stiffness > 0))
    phm::detail::raise<invalid_argument>(key(path, "stiffness"),
                                    ": must be positive for the compliant drivetrain (use rigid = true), got ",
                                    p.stiffness);
  validate(p.friction, key(path, "friction"));
  validate(p.drive, key(path, "drive"));
  validate(p.disturbance, key(path, "disturbance"));
  non_negative(p.disturbance_frequency, path, "disturbance_frequency");
  finite(p.disturbance_phase, path, "disturbance_phase");
}

void validate(const IntegratorOptions& o, std::string_view path) {
  non_negative(o.abs_tol, path, "abs_tol");
  non_negative(o.rel_tol, path, "rel_tol");
  if (!(o.abs_tol > 0 || o.rel_tol > 0))
    phm::detail::raise<invalid_argument>(key(path, "abs_tol"), ": abs_tol and rel_tol cannot both be 0");
  positive(o.max_step, path, "max_step");
  positive(o.initial_step, path, "initial_step");
  positive(o.event_tol, path, "event_tol");
  non_negative(o.fixed_step, path, "fixed_step");
  if (o.max_steps == 0) phm::detail::raise<invalid_argument>(key(path, "max_steps"), ": must be positive, got 0");
}

void validate(const SimulationOptions& o, std::string_view path) {
  positive(o.duration, path, "duration");
  positive(o.sample_rate, path, "sample_rate");
  if (!(o.duration * o.sample_rate >= 1) || o.duration * o.sample_rate > 1e9)
    phm::detail::raise<invalid_argument>(key(path, "duration"), ": duration * sample_rate must be in [1, 1e9] samples, got ",
                                    o.duration * o.sample_rate);
  validate(o.integrator, key(path, "integrator"));
  finite(o.initial.motor_phi, path, "initial.motor_phi");
  finite(o.initial.motor_omega, path, "initial.motor_omega");
  finite(o.initial.load_phi, path, "initial.load_phi");
  finite(o.initial.load_omega, path, "initial.load_omega");
}

std::string_view to_string(FrictionLaw law) noexcept {
  return law == FrictionLaw::regularized ? "regularized" : "stick_slip";
}
std::string_view to_string(DriveKind kind) noexcept {
  switch (kind) {
    case DriveKind::trapezoid: return "trapezoid";
    case DriveKind::sine: return "sine";
    case DriveKind::constant: return "constant";
    case DriveKind::custom: return "custom";
  }
  return "unknown";
}
std::string_view to_string(DisturbanceKind kind) noexcept {
  switch (kind) {
    case DisturbanceKind::none: return "none";
    case DisturbanceKind::constant: return "constant";
    case DisturbanceKind::exp_growth: return "exp_growth";
    case DisturbanceKind::schedule: return "schedule";
    case DisturbanceKind::custom: return "custom";
  }
  return "unknown";
}

}  // namespace phm::dynamics
