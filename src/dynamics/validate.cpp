// Parameter validation of phm::dynamics: one message style everywhere,
// "<path>.<key>: <problem>, got <value>", so JSON errors and API errors read alike. Every
// per-field rule comes from the field tables (detail/config_fields.hpp); the rules that tie
// several fields together are written next to the table check of their struct.
#include <phm/dynamics/detail/config_fields.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace phm::dynamics {

using detail::Count;
using detail::Range;
using detail::TableRule;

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

/// The bearing's T(w) table: at least one row, the first at speed 0, speeds strictly
/// increasing, torques finite and non-negative (MSL BearingFriction tau_pos).
void check_friction_table(const TimeTable& table, const std::string& where) {
  if (table.empty()) phm::detail::raise<invalid_argument>(where, ": must have at least one row (w, tau), got none");
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string row = where + "[" + std::to_string(i) + "]";
    finite(table[i][0], row, "");
    finite(table[i][1], row, "");
    if (table[i][1] < 0) phm::detail::raise<invalid_argument>(row, ": torque must be non-negative, got ", table[i][1]);
    if (i > 0 && !(table[i][0] > table[i - 1][0]))
      phm::detail::raise<invalid_argument>(row, ": speeds must be strictly increasing, got ", table[i][0], " after ",
                                           table[i - 1][0]);
  }
  if (table.front()[0] != 0)
    phm::detail::raise<invalid_argument>(where, ": the first row must be at speed 0, got ", table.front()[0]);
}

void check_table(const TimeTable& table, const std::string& where, TableRule rule) {
  switch (rule) {
    case TableRule::friction: check_friction_table(table, where); break;
    case TableRule::non_negative: validate_time_table(table, where, 0.0); break;
    case TableRule::any: validate_time_table(table, where, -std::numeric_limits<double>::infinity()); break;
  }
}

void validate(const Sine<double>& sine, std::string_view path);

/// The validation visitor of the field tables: every field is checked, written or not.
struct Checker {
  std::string path;
  void number(const char* name, double x, Range range, bool /*written*/) const { detail::check_range(key(path, name), x, range); }
  void whole(const char*, int) const {}
  template <class U> void count(const char* name, U x, Count limits) const {
    detail::check_count(key(path, name), static_cast<std::uint64_t>(x), limits);
  }
  void boolean(const char*, bool) const {}
  void name(const char* name, const std::string& s) const {
    if (s.empty()) phm::detail::raise<invalid_argument>(key(path, name), ": must not be empty");
  }
  template <class E, std::size_t N> void choice(const char*, E, const std::array<E, N>&) const {}
  void table(const char* name, const TimeTable& t, TableRule rule, bool /*written*/) const { check_table(t, key(path, name), rule); }
  template <class T> void object(const char* name, const T& sub, bool /*written*/) const { validate(sub, key(path, name)); }
  template <class F> void callable(const char* name, const F& f, bool required) const {
    if (required && !f) phm::detail::raise<invalid_argument>(key(path, name), ": kind is custom but no callable was given");
  }
  void instants(const char* name, const std::vector<double>& times) const {
    for (const double t : times) finite(t, path, name);
  }
};

template <class T> void check_fields(const T& object, std::string_view path) {
  Checker checker{std::string(path)};
  detail::fields(object, checker);
}

void validate(const Sine<double>& sine, std::string_view path) { check_fields(sine, path); }

/// duration·sample_rate samples must be in [1, 1e9] (a grid of at least one sample, and one
/// that fits in memory).
void check_sample_count(double duration, double sample_rate, std::string_view path) {
  if (!(duration * sample_rate >= 1) || duration * sample_rate > 1e9)
    phm::detail::raise<invalid_argument>(key(path, "duration"), ": duration * sample_rate must be in [1, 1e9] samples, got ",
                                         duration * sample_rate);
}

}  // namespace

namespace detail {

void check_range(const std::string& where, double v, Range range) {
  const auto fail = [&](const char* problem) { phm::detail::raise<invalid_argument>(where, ": must be ", problem, ", got ", v); };
  const bool is_finite = std::isfinite(v);
  switch (range) {
    case Range::finite: if (!is_finite) fail("finite"); break;
    case Range::non_negative: if (!is_finite) fail("finite"); if (!(v >= 0)) fail("non-negative"); break;
    case Range::positive: if (!is_finite) fail("finite"); if (!(v > 0)) fail("positive"); break;
    case Range::at_least_one: if (!is_finite) fail("finite"); if (!(v >= 1)) fail(">= 1"); break;
    case Range::finite_non_negative: if (!is_finite || v < 0) fail("finite and non-negative"); break;
    case Range::below_half: if (!is_finite || v < 0 || v >= 0.5) fail("in [0, 0.5)"); break;
  }
}

void check_count(const std::string& where, std::uint64_t n, Count limits) {
  if (limits.positive && n == 0) phm::detail::raise<invalid_argument>(where, ": must be positive, got 0");
  if (n > limits.max) phm::detail::raise<invalid_argument>(where, ": must be at most ", limits.max, ", got ", n);
}

}  // namespace detail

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
  check_fields(tr, path);
  if (tr.rising + tr.width + tr.falling > tr.period * (1 + 1e-12))
    phm::detail::raise<invalid_argument>(key(path, "period"), ": must be >= rising + width + falling = ",
                                    tr.rising + tr.width + tr.falling, ", got ", tr.period);
}

void validate(const BearingFriction& f, std::string_view path) { check_fields(f, path); }

void validate(const Drive& d, std::string_view path) { check_fields(d, path); }

void validate(const Disturbance& d, std::string_view path) {
  check_fields(d, path);
  if (d.kind == DisturbanceKind::schedule && d.schedule.empty())
    phm::detail::raise<invalid_argument>(key(path, "schedule"), ": kind is schedule but the table is empty");
}

void validate(const Drivetrain& p, std::string_view path) {
  check_fields(p, path);
  if (!p.rigid && !(p.stiffness > 0))
    phm::detail::raise<invalid_argument>(key(path, "stiffness"),
                                    ": must be positive for the compliant drivetrain (use rigid = true), got ",
                                    p.stiffness);
}

void validate(const Mode& m, std::string_view path) { check_fields(m, path); }

void validate(const IntegratorOptions& o, std::string_view path) {
  check_fields(o, path);
  if (!(o.abs_tol > 0 || o.rel_tol > 0))
    phm::detail::raise<invalid_argument>(key(path, "abs_tol"), ": abs_tol and rel_tol cannot both be 0");
}

void validate(const SimulationOptions& o, std::string_view path) {
  detail::check_range(key(path, "duration"), o.duration, Range::positive);
  detail::check_range(key(path, "sample_rate"), o.sample_rate, Range::positive);
  check_sample_count(o.duration, o.sample_rate, path);
  validate(o.integrator, key(path, "integrator"));
  finite(o.initial.motor_phi, path, "initial.motor_phi");
  finite(o.initial.motor_omega, path, "initial.motor_omega");
  finite(o.initial.load_phi, path, "initial.load_phi");
  finite(o.initial.load_omega, path, "initial.load_omega");
}

void validate(const ScenarioOptions& o, std::string_view path) {
  check_fields(o, path);
  check_sample_count(o.duration, o.sample_rate, path);
  if (!(o.transient < o.duration))
    phm::detail::raise<invalid_argument>(key(path, "transient"), ": must be shorter than the duration ", o.duration,
                                         ", got ", o.transient);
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
