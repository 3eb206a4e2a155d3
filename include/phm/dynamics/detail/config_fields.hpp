// The field tables of the drivetrain, its friction, drive and disturbance, the degradation
// modes and the scenario options: each field is listed ONCE here (JSON key, member, range rule,
// whether it is written), and the same table drives validation (src/dynamics/validate.cpp), the
// JSON reader and the JSON writer (src/dynamics/json.cpp), so the three cannot drift apart.
// The meaning and unit of each field is documented on the struct member it names.
//
// A table is `fields(object, visitor)`; the visitor is called with
//   v.number(key, double&, Range, written)      a finite number with a range rule
//   v.whole(key, int&)                          an integer stored as a JSON number (nperiod)
//   v.count(key, unsigned integer&, Count)      a non-negative integer (seeds, threads, steps)
//   v.boolean(key, bool&)
//   v.name(key, std::string&)                   a required, non-empty name
//   v.choice(key, Enum&, readable values)       an enumeration by its to_string() name
//   v.table(key, TimeTable&, TableRule, written)
//   v.object(key, Sub&, written)                a nested object with its own table
//   v.callable(key, std::function&, required)   API only: a user callable (never in a file)
//   v.instants(key, std::vector<double>&)       API only: finite instants (never in a file)
// `written` == false leaves the field out of the JSON the writer produces (fields that do not
// apply to the selected kind, or optional tables when empty, or mode fields at their default);
// the reader accepts every key, the validator checks every field. Rules that tie several fields
// together (e.g. period >= rising + width + falling) are in validate.cpp next to the table check.
#ifndef PHM_DYNAMICS_DETAIL_CONFIG_FIELDS_HPP
#define PHM_DYNAMICS_DETAIL_CONFIG_FIELDS_HPP

#include <phm/dynamics/modes.hpp>
#include <phm/dynamics/scenario.hpp>
#include <phm/dynamics/simulate.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

namespace phm::dynamics::detail {

/// What a number must satisfy; each rule has one message (validate.cpp, check_range).
enum class Range {
  finite,               ///< "must be finite"
  non_negative,         ///< finite, then "must be non-negative"
  positive,             ///< finite, then "must be positive"
  at_least_one,         ///< finite, then "must be >= 1"
  finite_non_negative,  ///< "must be finite and non-negative" (one message for both)
  below_half,           ///< "must be in [0, 0.5)"
};

/// What a time table must satisfy (validate.cpp, check_table).
enum class TableRule {
  friction,      ///< the bearing's T(w): >= 1 row, first at speed 0, speeds increasing, torques >= 0
  non_negative,  ///< times strictly increasing, values >= 0 (may be empty)
  any,           ///< times strictly increasing, finite values (may be empty)
};

/// Limits of an unsigned integer field.
struct Count {
  bool positive = false;                                    ///< 0 refused ("must be positive")
  std::uint64_t max = std::numeric_limits<std::uint64_t>::max();  ///< "must be at most <max>"
};

/// Throws "<where>: must be <rule>, got <value>" for a number that breaks its range rule.
void check_range(const std::string& where, double value, Range range);
/// Throws "<where>: must be positive, got 0" / "must be at most <max>, got <n>".
void check_count(const std::string& where, std::uint64_t n, Count limits);

/// S is T, const or not: one table serves the reader (mutable) and the writer/validator (const).
template <class S, class T>
concept FieldsOf = std::same_as<std::remove_const_t<S>, T>;

/// The values the reader accepts for each enumeration (custom kinds hold a callable: API only).
inline constexpr std::array readable_drive_kinds{DriveKind::trapezoid, DriveKind::sine, DriveKind::constant};
inline constexpr std::array readable_disturbance_kinds{DisturbanceKind::none, DisturbanceKind::constant,
                                                       DisturbanceKind::exp_growth, DisturbanceKind::schedule};
inline constexpr std::array readable_friction_laws{FrictionLaw::stick_slip, FrictionLaw::regularized};

/// MSL Blocks.Sources.Trapezoid (sources.hpp); cross rule: period >= rising + width + falling.
template <FieldsOf<Trapezoid<double>> S, class V> void fields(S& t, V& v) {
  v.number("amplitude", t.amplitude, Range::finite, true);
  v.number("rising", t.rising, Range::non_negative, true);
  v.number("width", t.width, Range::non_negative, true);
  v.number("falling", t.falling, Range::non_negative, true);
  v.number("period", t.period, Range::positive, true);
  v.whole("nperiod", t.nperiod);
  v.number("offset", t.offset, Range::finite, true);
  v.number("start_time", t.start_time, Range::finite, true);
}

/// MSL Blocks.Sources.Sine (sources.hpp).
template <FieldsOf<Sine<double>> S, class V> void fields(S& s, V& v) {
  v.number("amplitude", s.amplitude, Range::finite, true);
  v.number("frequency", s.frequency, Range::positive, true);
  v.number("phase", s.phase, Range::finite, true);
  v.number("offset", s.offset, Range::finite, true);
  v.number("start_time", s.start_time, Range::finite, true);
}

/// BearingFriction (drivetrain.hpp).
template <FieldsOf<BearingFriction> S, class V> void fields(S& f, V& v) {
  v.table("tau_pos", f.tau_pos, TableRule::friction, true);
  v.number("peak", f.peak, Range::at_least_one, true);
  v.choice("law", f.law, readable_friction_laws);
  v.number("regularization_speed", f.regularization_speed, Range::positive, true);
  v.table("tau_scale", f.tau_scale, TableRule::non_negative, !f.tau_scale.empty());
}

/// Drive (drivetrain.hpp): only the block of the selected kind is written.
template <FieldsOf<Drive> S, class V> void fields(S& d, V& v) {
  v.choice("kind", d.kind, readable_drive_kinds);
  v.object("trapezoid", d.trapezoid, d.kind == DriveKind::trapezoid);
  v.object("sine", d.sine, d.kind == DriveKind::sine);
  v.number("constant", d.constant, Range::finite, d.kind == DriveKind::constant);
  v.callable("custom", d.custom, d.kind == DriveKind::custom);
  v.instants("custom_kinks", d.custom_kinks);
  v.number("scale", d.scale, Range::non_negative, true);
  v.number("ripple_amplitude", d.ripple_amplitude, Range::finite, true);
  v.number("ripple_frequency", d.ripple_frequency, Range::positive, true);
}

/// Disturbance (drivetrain.hpp): only the parameters of the selected kind are written.
/// Cross rule: kind schedule needs a non-empty schedule.
template <FieldsOf<Disturbance> S, class V> void fields(S& d, V& v) {
  v.choice("kind", d.kind, readable_disturbance_kinds);
  v.number("amplitude", d.amplitude, Range::finite, d.kind == DisturbanceKind::constant);
  v.number("A0", d.initial_amplitude, Range::finite, d.kind == DisturbanceKind::exp_growth);
  v.number("k", d.growth_rate, Range::finite, d.kind == DisturbanceKind::exp_growth);
  v.number("t0", d.start_time, Range::finite, d.kind == DisturbanceKind::exp_growth);
  v.table("schedule", d.schedule, TableRule::any, d.kind == DisturbanceKind::schedule);
  v.callable("custom", d.custom, d.kind == DisturbanceKind::custom);
}

/// Drivetrain (drivetrain.hpp); cross rule: the compliant variant needs stiffness > 0.
template <FieldsOf<Drivetrain> S, class V> void fields(S& p, V& v) {
  v.number("motor_inertia", p.motor_inertia, Range::positive, true);
  v.number("load_inertia", p.load_inertia, Range::positive, true);
  v.number("stiffness", p.stiffness, Range::non_negative, true);
  v.number("damping", p.damping, Range::non_negative, true);
  v.number("spring_offset", p.spring_offset, Range::finite, true);
  v.boolean("rigid", p.rigid);
  v.object("friction", p.friction, true);
  v.object("drive", p.drive, true);
  v.object("disturbance", p.disturbance, true);
  v.number("disturbance_frequency", p.disturbance_frequency, Range::non_negative, true);
  v.number("disturbance_phase", p.disturbance_phase, Range::finite, true);
}

/// Mode (modes.hpp): name, healthy, bearing_tau and disturbance always written; the other
/// fields only when they differ from the default (so Table 2 files stay short). The ripple
/// pair is written together.
template <FieldsOf<Mode> S, class V> void fields(S& m, V& v) {
  static const Mode defaults;
  const bool ripple = m.ripple_amplitude != defaults.ripple_amplitude || m.ripple_frequency != defaults.ripple_frequency;
  v.name("name", m.name);
  v.boolean("healthy", m.healthy);
  v.number("bearing_tau", m.bearing_tau, Range::non_negative, true);
  v.table("bearing_tau_schedule", m.bearing_tau_schedule, TableRule::non_negative, !m.bearing_tau_schedule.empty());
  v.object("disturbance", m.disturbance, true);
  v.number("drive_scale", m.drive_scale, Range::non_negative, m.drive_scale != defaults.drive_scale);
  v.number("ripple_amplitude", m.ripple_amplitude, Range::finite, ripple);
  v.number("ripple_frequency", m.ripple_frequency, Range::positive, ripple);
  v.number("alpha_bias", m.alpha_bias, Range::finite, m.alpha_bias != defaults.alpha_bias);
  v.number("noise_scale", m.noise_scale, Range::non_negative, m.noise_scale != defaults.noise_scale);
  v.number("noise_growth", m.noise_growth, Range::non_negative, m.noise_growth != defaults.noise_growth);
}

/// IntegratorOptions (simulate.hpp); cross rule: abs_tol and rel_tol not both 0.
/// `track_energy` is an API switch of simulate(), not part of a configuration file.
template <FieldsOf<IntegratorOptions> S, class V> void fields(S& o, V& v) {
  v.number("abs_tol", o.abs_tol, Range::non_negative, true);
  v.number("rel_tol", o.rel_tol, Range::non_negative, true);
  v.number("max_step", o.max_step, Range::positive, true);
  v.number("initial_step", o.initial_step, Range::positive, true);
  v.number("event_tol", o.event_tol, Range::positive, true);
  v.count("max_steps", o.max_steps, Count{.positive = true});
  v.number("fixed_step", o.fixed_step, Range::non_negative, true);
}

/// ScenarioOptions (scenario.hpp); cross rules: duration·sample_rate in [1, 1e9] samples,
/// transient < duration.
template <FieldsOf<ScenarioOptions> S, class V> void fields(S& o, V& v) {
  v.number("duration", o.duration, Range::positive, true);
  v.number("sample_rate", o.sample_rate, Range::positive, true);
  v.number("transient", o.transient, Range::finite_non_negative, true);
  v.number("alpha_noise", o.alpha_noise, Range::finite_non_negative, true);
  v.number("friction_jitter", o.friction_jitter, Range::below_half, true);
  v.count("seed", o.seed, Count{});
  v.count("threads", o.threads, Count{.max = 4096});
  v.object("integrator", o.integrator, true);
}

}  // namespace phm::dynamics::detail

#endif  // PHM_DYNAMICS_DETAIL_CONFIG_FIELDS_HPP
