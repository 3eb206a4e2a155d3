// Contract of the field tables (detail/config_fields.hpp), over EVERY field they list: a
// non-default value survives the JSON round trip, a value that breaks the field's rule is
// refused by validate() and by the reader with "<object>.<key>" in the message, and an unknown
// key is refused in every object of the file. The tables are walked by visitors written here,
// so a field added to a table is tested without touching this file.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/dynamics/detail/config_fields.hpp>
#include <phm/dynamics/json.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

using namespace phm::dynamics;
namespace fd = phm::dynamics::detail;
using nlohmann::json;

namespace {

/// One field as the tables list it, with its dotted path from the root object.
struct FieldInfo {
  std::string path;
  bool written = true;
  bool has_bad_value = true;  ///< a value the validator must refuse exists
  std::string rule;           ///< the rule, spelled for the listing test
};

const char* rule_name(fd::Range r) {
  switch (r) {
    case fd::Range::finite: return "finite";
    case fd::Range::non_negative: return "non_negative";
    case fd::Range::positive: return "positive";
    case fd::Range::at_least_one: return "at_least_one";
    case fd::Range::finite_non_negative: return "finite_non_negative";
    case fd::Range::below_half: return "below_half";
  }
  return "?";
}
const char* rule_name(fd::TableRule r) {
  switch (r) {
    case fd::TableRule::friction: return "table:friction";
    case fd::TableRule::non_negative: return "table:non_negative";
    case fd::TableRule::any: return "table:any";
  }
  return "?";
}

/// Lists the fields in visiting order.
struct Lister {
  std::string path;
  std::vector<FieldInfo>* out;
  bool written = true;
  void add(const char* key, bool w, bool has_bad, std::string rule) {
    out->push_back({path + "." + key, written && w, has_bad, std::move(rule)});
  }
  void number(const char* key, const double&, fd::Range r, bool w) { add(key, w, true, rule_name(r)); }
  void whole(const char* key, const int&) { add(key, true, false, "integer"); }  // integer-ness is a JSON matter
  template <class U> void count(const char* key, const U&, fd::Count c) {
    const bool bounded = c.max < std::numeric_limits<std::uint64_t>::max();
    add(key, true, c.positive || bounded,
        std::string("count") + (c.positive ? ">0" : "") + (bounded ? "<=" + std::to_string(c.max) : ""));
  }
  void boolean(const char* key, const bool&) { add(key, true, false, "boolean"); }
  void name(const char* key, const std::string&) { add(key, true, true, "name"); }
  template <class E, std::size_t N> void choice(const char*, const E&, const std::array<E, N>&) {}
  void table(const char* key, const TimeTable&, fd::TableRule r, bool w) { add(key, w, true, rule_name(r)); }
  template <class T> void object(const char* key, const T& sub, bool w) {
    Lister inner{path + "." + key, out, written && w};
    fd::fields(sub, inner);
  }
  template <class F> void callable(const char*, const F&, bool) {}
  void instants(const char*, const std::vector<double>&) {}
};

/// Changes the field number `target` (in visiting order) to another valid value or to a bad one.
struct Mutator {
  std::size_t target;
  bool bad;
  std::size_t seen = 0;
  bool hit() { return seen++ == target; }
  static double bad_value(fd::Range r) {
    switch (r) {
      case fd::Range::finite: return std::numeric_limits<double>::quiet_NaN();
      case fd::Range::non_negative:
      case fd::Range::finite_non_negative: return -1;
      case fd::Range::positive: return 0;
      case fd::Range::at_least_one:
      case fd::Range::below_half: return 0.5;
    }
    return 0;
  }
  void number(const char*, double& x, fd::Range r, bool) {
    if (hit()) x = bad ? bad_value(r) : x + 0.125;  // + 0.125 keeps every cross rule of the defaults
  }
  void whole(const char*, int& x) {
    if (hit()) x += 3;
  }
  template <class U> void count(const char*, U& x, fd::Count c) {
    if (hit()) x = bad ? static_cast<U>(c.positive ? 0 : c.max + 1) : static_cast<U>(x + 1);
  }
  void boolean(const char*, bool& x) {
    if (hit()) x = !x;
  }
  void name(const char*, std::string& s) {
    if (hit()) s = bad ? "" : s + "x";
  }
  template <class E, std::size_t N> void choice(const char*, E&, const std::array<E, N>&) {}
  void table(const char*, TimeTable& t, fd::TableRule, bool) {
    if (!hit()) return;
    if (bad) t = {{0.0, 1.0}, {-0.5, 1.0}};  // times not increasing
    else t.push_back({t.empty() ? 0.0 : t.back()[0] + 1, t.empty() ? 0.5 : t.back()[1] + 0.125});
  }
  template <class T> void object(const char*, T& sub, bool) { fd::fields(sub, *this); }
  template <class F> void callable(const char*, F&, bool) {}
  void instants(const char*, std::vector<double>&) {}
};

template <class T> struct Io;
template <> struct Io<Drivetrain> {
  static constexpr const char* root = "drivetrain";
  static json write(const Drivetrain& x) { return drivetrain_to_json(x); }
  static Drivetrain read(const json& j) { return drivetrain_from_json(j, root); }
};
template <> struct Io<Mode> {
  static constexpr const char* root = "mode";
  static json write(const Mode& x) { return mode_to_json(x); }
  static Mode read(const json& j) { return mode_from_json(j, root); }
};
template <> struct Io<ScenarioOptions> {
  static constexpr const char* root = "scenario";
  static json write(const ScenarioOptions& x) { return scenario_to_json(x); }
  static ScenarioOptions read(const json& j) { return scenario_from_json(j, root); }
};

template <class T> std::vector<FieldInfo> list_fields(const T& x) {
  std::vector<FieldInfo> out;
  Lister lister{Io<T>::root, &out};
  fd::fields(x, lister);
  return out;
}

template <class T> T mutated(const T& x, std::size_t field, bool bad) {
  T y = x;
  Mutator m{field, bad};
  fd::fields(y, m);
  REQUIRE(m.seen > field);
  return y;
}

/// Every object node of a written file gets an unknown key; the reader must name it.
template <class T> void check_unknown_keys(const json& doc, const json::json_pointer& at, const std::string& path) {
  json bad = doc;
  bad[at]["zz_unknown"] = 1;
  CHECK_THROWS_WITH(Io<T>::read(bad), Catch::Contains(path + ".zz_unknown: unknown key"));
  for (const auto& [key, value] : doc[at].items())
    if (value.is_object()) check_unknown_keys<T>(doc, at / key, path + "." + key);
}

/// The contract over one context (one combination of kinds); returns the paths round-tripped.
template <class T> void check_context(const T& x, std::map<std::string, bool>& covered) {
  validate(x, Io<T>::root);  // the context itself is valid
  const json original = Io<T>::write(x);
  const std::vector<FieldInfo> fields = list_fields(x);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    INFO(fields[i].path);
    covered.emplace(fields[i].path, false);
    const T other = mutated(x, i, false);
    validate(other, Io<T>::root);
    if (list_fields(other)[i].written) {
      const json file = Io<T>::write(other);
      CHECK(file != original);  // the new value reached the file ...
      CHECK(Io<T>::write(Io<T>::read(json::parse(file.dump()))) == file);  // ... and came back
      covered[fields[i].path] = true;
    }
    if (!fields[i].has_bad_value) continue;
    const T bad = mutated(x, i, true);
    const std::string named = fields[i].path + (fields[i].path.ends_with("name") ? ":" : "");
    CHECK_THROWS_WITH(validate(bad, Io<T>::root), Catch::Contains(named));
    if (list_fields(bad)[i].written) CHECK_THROWS_WITH(Io<T>::read(Io<T>::write(bad)), Catch::Contains(named));
  }
  check_unknown_keys<T>(original, json::json_pointer(), Io<T>::root);
}

void require_all_covered(const std::map<std::string, bool>& covered) {
  for (const auto& [path, done] : covered) {
    INFO(path << " was never written in any context, so its round trip is untested");
    CHECK(done);
  }
}

}  // namespace

TEST_CASE("config fields: every drivetrain field round-trips, is range-checked and named", "[dynamics][json][contract]") {
  std::vector<Drivetrain> contexts(4);
  contexts[1].drive.kind = DriveKind::sine;
  contexts[1].disturbance.kind = DisturbanceKind::exp_growth;
  contexts[1].friction.tau_scale = {{0.0, 1.0}, {5.0, 1.5}};
  contexts[2].drive.kind = DriveKind::constant;
  contexts[2].disturbance.kind = DisturbanceKind::constant;
  contexts[3].rigid = true;
  contexts[3].disturbance.kind = DisturbanceKind::schedule;
  contexts[3].disturbance.schedule = {{0.0, 0.001}, {4.0, 0.002}};
  std::map<std::string, bool> covered;
  for (const auto& c : contexts) check_context(c, covered);
  require_all_covered(covered);
  CHECK(covered.size() == 34);  // 8 drivetrain keys, 4 friction, 17 drive (trapezoid 8, sine 5), 5 disturbance
}

TEST_CASE("config fields: every mode field round-trips, is range-checked and named", "[dynamics][json][contract]") {
  const auto paper = paper_modes();
  std::vector<Mode> contexts = {paper[0], paper[5], paper[9]};
  Mode scheduled = fmea_mode("bearing", 0.5, "S");
  scheduled.disturbance.kind = DisturbanceKind::schedule;
  scheduled.disturbance.schedule = {{0.0, 0.0}, {10.0, 0.01}};
  contexts.push_back(scheduled);
  std::map<std::string, bool> covered;
  for (const auto& c : contexts) check_context(c, covered);
  require_all_covered(covered);
  CHECK(covered.size() == 15);  // 10 mode keys and 5 disturbance keys
}

TEST_CASE("config fields: every scenario field round-trips, is range-checked and named", "[dynamics][json][contract]") {
  std::map<std::string, bool> covered;
  check_context(ScenarioOptions{}, covered);
  require_all_covered(covered);
  CHECK(covered.size() == 14);  // 7 scenario keys and the integrator object's 7
}

TEST_CASE("config fields: cross-field rules keep their messages", "[dynamics][json][unit]") {
  Drivetrain d;
  d.drive.trapezoid.period = 0.2;  // < rising + width + falling = 0.25
  CHECK_THROWS_WITH(validate(d), Catch::Contains("drivetrain.drive.trapezoid.period: must be >= rising + width + falling"));
  d = Drivetrain{};
  d.stiffness = 0;
  CHECK_THROWS_WITH(validate(d), Catch::Contains("drivetrain.stiffness: must be positive for the compliant drivetrain"));
  d = Drivetrain{};
  d.disturbance.kind = DisturbanceKind::schedule;
  CHECK_THROWS_WITH(validate(d), Catch::Contains("drivetrain.disturbance.schedule: kind is schedule but the table is empty"));
  d = Drivetrain{};
  d.drive.kind = DriveKind::custom;
  CHECK_THROWS_WITH(validate(d), Catch::Contains("drivetrain.drive.custom: kind is custom but no callable was given"));
  d.drive.custom = [](double) { return 0.0; };
  CHECK_THROWS_WITH(drivetrain_to_json(d), Catch::Contains("a custom drive (user callable) cannot be written"));
  ScenarioOptions s;
  s.transient = s.duration;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("scenario.transient: must be shorter than the duration"));
  s = ScenarioOptions{};
  s.integrator.abs_tol = 0;
  s.integrator.rel_tol = 0;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("scenario.integrator.abs_tol: abs_tol and rel_tol cannot both be 0"));
  json j = scenario_to_json(ScenarioOptions{});
  j["threads"] = 5000;
  CHECK_THROWS_WITH(scenario_from_json(j), Catch::Contains("scenario.threads: must be at most 4096, got 5000"));
  json m = mode_to_json(paper_modes()[0]);
  m.erase("name");
  CHECK_THROWS_WITH(mode_from_json(m), Catch::Contains("mode.name: is required"));
  json t = drivetrain_to_json(Drivetrain{});
  t["drive"]["trapezoid"]["nperiod"] = 2.5;
  CHECK_THROWS_WITH(drivetrain_from_json(t), Catch::Contains("drivetrain.drive.trapezoid.nperiod: must be an integer"));
}

TEST_CASE("config fields: the rule of every field, as reviewed against the hand-written checks they replaced",
          "[dynamics][json][unit]") {
  // The contract cases above prove that validation, reading and writing follow the tables; this
  // listing pins the tables themselves, so a changed rule is a visible change of this test.
  std::string listing;
  const auto add = [&](const std::vector<FieldInfo>& fields) {
    for (const auto& f : fields) listing += f.path + " " + f.rule + "\n";
  };
  add(list_fields(Drivetrain{}));
  add(list_fields(Mode{}));
  add(list_fields(ScenarioOptions{}));
  const std::string expected =
      "drivetrain.motor_inertia positive\n"
      "drivetrain.load_inertia positive\n"
      "drivetrain.stiffness non_negative\n"
      "drivetrain.damping non_negative\n"
      "drivetrain.spring_offset finite\n"
      "drivetrain.rigid boolean\n"
      "drivetrain.friction.tau_pos table:friction\n"
      "drivetrain.friction.peak at_least_one\n"
      "drivetrain.friction.regularization_speed positive\n"
      "drivetrain.friction.tau_scale table:non_negative\n"
      "drivetrain.drive.trapezoid.amplitude finite\n"
      "drivetrain.drive.trapezoid.rising non_negative\n"
      "drivetrain.drive.trapezoid.width non_negative\n"
      "drivetrain.drive.trapezoid.falling non_negative\n"
      "drivetrain.drive.trapezoid.period positive\n"
      "drivetrain.drive.trapezoid.nperiod integer\n"
      "drivetrain.drive.trapezoid.offset finite\n"
      "drivetrain.drive.trapezoid.start_time finite\n"
      "drivetrain.drive.sine.amplitude finite\n"
      "drivetrain.drive.sine.frequency positive\n"
      "drivetrain.drive.sine.phase finite\n"
      "drivetrain.drive.sine.offset finite\n"
      "drivetrain.drive.sine.start_time finite\n"
      "drivetrain.drive.constant finite\n"
      "drivetrain.drive.scale non_negative\n"
      "drivetrain.drive.ripple_amplitude finite\n"
      "drivetrain.drive.ripple_frequency positive\n"
      "drivetrain.disturbance.amplitude finite\n"
      "drivetrain.disturbance.A0 finite\n"
      "drivetrain.disturbance.k finite\n"
      "drivetrain.disturbance.t0 finite\n"
      "drivetrain.disturbance.schedule table:any\n"
      "drivetrain.disturbance_frequency non_negative\n"
      "drivetrain.disturbance_phase finite\n"
      "mode.name name\n"
      "mode.healthy boolean\n"
      "mode.bearing_tau non_negative\n"
      "mode.bearing_tau_schedule table:non_negative\n"
      "mode.disturbance.amplitude finite\n"
      "mode.disturbance.A0 finite\n"
      "mode.disturbance.k finite\n"
      "mode.disturbance.t0 finite\n"
      "mode.disturbance.schedule table:any\n"
      "mode.drive_scale non_negative\n"
      "mode.ripple_amplitude finite\n"
      "mode.ripple_frequency positive\n"
      "mode.alpha_bias finite\n"
      "mode.noise_scale non_negative\n"
      "mode.noise_growth non_negative\n"
      "scenario.duration positive\n"
      "scenario.sample_rate positive\n"
      "scenario.transient finite_non_negative\n"
      "scenario.alpha_noise finite_non_negative\n"
      "scenario.friction_jitter below_half\n"
      "scenario.seed count\n"
      "scenario.threads count<=4096\n"
      "scenario.integrator.abs_tol non_negative\n"
      "scenario.integrator.rel_tol non_negative\n"
      "scenario.integrator.max_step positive\n"
      "scenario.integrator.initial_step positive\n"
      "scenario.integrator.event_tol positive\n"
      "scenario.integrator.max_steps count>0\n"
      "scenario.integrator.fixed_step non_negative\n";
  CHECK(listing == expected);
}
