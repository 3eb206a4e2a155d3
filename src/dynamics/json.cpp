// JSON reading and writing for phm::dynamics (see include/phm/dynamics/json.hpp).
#include <phm/dynamics/json.hpp>

#include <phm/io.hpp>

#include <cmath>
#include <set>
#include <string>

namespace phm::dynamics {

using nlohmann::json;

namespace {

std::string type_of(const json& j) { return j.is_null() ? "null" : j.type_name(); }
std::string shown(const json& j) { return io::JsonReader::shown(j); }

/// The shared configuration reader (unknown keys rejected, key named in every message).
using Reader = io::JsonReader;

/// An optional array of [x, y] pairs (a time table).
TimeTable read_table(Reader& r, const char* key, TimeTable fallback) {
  const json* v = r.find(key);
  if (!v) return fallback;
  if (!v->is_array()) phm::detail::raise<invalid_argument>(r.at(key), ": must be an array of [x, y] pairs, got ", shown(*v));
  TimeTable t;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& row = (*v)[i];
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      phm::detail::raise<invalid_argument>(r.at(key), "[", i, "]: must be a pair of numbers [x, y], got ", shown(row));
    t.push_back({row[0].get<double>(), row[1].get<double>()});
  }
  return t;
}

json table_json(const TimeTable& t) {
  json a = json::array();
  for (const auto& r : t) a.push_back({r[0], r[1]});
  return a;
}

template <class Enum, std::size_t N>
Enum parse_enum(const std::string& s, const std::array<Enum, N>& values, const std::string& where) {
  std::string list;
  for (const Enum v : values) {
    if (to_string(v) == s) return v;
    list += (list.empty() ? "" : ", ") + std::string(to_string(v));
  }
  phm::detail::raise<invalid_argument>(where, ": unknown value \"", s, "\" (expected one of: ", list, ")");
}

json trapezoid_json(const Trapezoid<double>& t) {
  return {{"amplitude", t.amplitude}, {"rising", t.rising},   {"width", t.width},   {"falling", t.falling},
          {"period", t.period},       {"nperiod", t.nperiod}, {"offset", t.offset}, {"start_time", t.start_time}};
}
Trapezoid<double> trapezoid_read(const json& j, const std::string& path) {
  Reader r(j, path);
  Trapezoid<double> t = paper_trapezoid<double>();
  t.amplitude = r.number("amplitude", t.amplitude);
  t.rising = r.number("rising", t.rising);
  t.width = r.number("width", t.width);
  t.falling = r.number("falling", t.falling);
  t.period = r.number("period", t.period);
  const double np = r.number("nperiod", t.nperiod);
  if (np != std::floor(np) || std::abs(np) > 1e9) phm::detail::raise<invalid_argument>(r.at("nperiod"), ": must be an integer, got ", np);
  t.nperiod = static_cast<int>(np);
  t.offset = r.number("offset", t.offset);
  t.start_time = r.number("start_time", t.start_time);
  r.finish();
  return t;
}

json disturbance_json(const Disturbance& d) {
  json j = {{"kind", std::string(to_string(d.kind))}};
  switch (d.kind) {
    case DisturbanceKind::none: break;
    case DisturbanceKind::constant: j["amplitude"] = d.amplitude; break;
    case DisturbanceKind::exp_growth:
      j["A0"] = d.initial_amplitude;
      j["k"] = d.growth_rate;
      j["t0"] = d.start_time;
      break;
    case DisturbanceKind::schedule: j["schedule"] = table_json(d.schedule); break;
    case DisturbanceKind::custom:
      phm::detail::raise<invalid_argument>("phm::dynamics: a custom disturbance (user callable) cannot be written to JSON");
  }
  return j;
}
Disturbance disturbance_read(const json& j, const std::string& path) {
  Reader r(j, path);
  Disturbance d;
  static constexpr std::array kinds{DisturbanceKind::none, DisturbanceKind::constant, DisturbanceKind::exp_growth,
                                    DisturbanceKind::schedule};
  d.kind = parse_enum(r.text("kind", "none"), kinds, r.at("kind"));
  d.amplitude = r.number("amplitude", d.amplitude);
  d.initial_amplitude = r.number("A0", d.initial_amplitude);
  d.growth_rate = r.number("k", d.growth_rate);
  d.start_time = r.number("t0", d.start_time);
  d.schedule = read_table(r, "schedule", {});
  r.finish();
  validate(d, path);
  return d;
}

}  // namespace

json drivetrain_to_json(const Drivetrain& p) {
  json friction = {{"tau_pos", table_json(p.friction.tau_pos)},
                   {"peak", p.friction.peak},
                   {"law", std::string(to_string(p.friction.law))},
                   {"regularization_speed", p.friction.regularization_speed}};
  if (!p.friction.tau_scale.empty()) friction["tau_scale"] = table_json(p.friction.tau_scale);
  json drive = {{"kind", std::string(to_string(p.drive.kind))},
                {"scale", p.drive.scale},
                {"ripple_amplitude", p.drive.ripple_amplitude},
                {"ripple_frequency", p.drive.ripple_frequency}};
  switch (p.drive.kind) {
    case DriveKind::trapezoid: drive["trapezoid"] = trapezoid_json(p.drive.trapezoid); break;
    case DriveKind::sine:
      drive["sine"] = {{"amplitude", p.drive.sine.amplitude}, {"frequency", p.drive.sine.frequency},
                       {"phase", p.drive.sine.phase},         {"offset", p.drive.sine.offset},
                       {"start_time", p.drive.sine.start_time}};
      break;
    case DriveKind::constant: drive["constant"] = p.drive.constant; break;
    case DriveKind::custom:
      phm::detail::raise<invalid_argument>("phm::dynamics: a custom drive (user callable) cannot be written to JSON");
  }
  return {{"motor_inertia", p.motor_inertia},
          {"load_inertia", p.load_inertia},
          {"stiffness", p.stiffness},
          {"damping", p.damping},
          {"spring_offset", p.spring_offset},
          {"rigid", p.rigid},
          {"friction", friction},
          {"drive", drive},
          {"disturbance", disturbance_json(p.disturbance)},
          {"disturbance_frequency", p.disturbance_frequency},
          {"disturbance_phase", p.disturbance_phase}};
}

Drivetrain drivetrain_from_json(const json& j, std::string_view path_view) {
  const std::string path(path_view);
  Reader r(j, path);
  Drivetrain p;
  p.motor_inertia = r.number("motor_inertia", p.motor_inertia);
  p.load_inertia = r.number("load_inertia", p.load_inertia);
  p.stiffness = r.number("stiffness", p.stiffness);
  p.damping = r.number("damping", p.damping);
  p.spring_offset = r.number("spring_offset", p.spring_offset);
  p.rigid = r.boolean("rigid", p.rigid);
  if (const json* f = r.find("friction")) {
    Reader fr(*f, r.at("friction"));
    p.friction.tau_pos = read_table(fr, "tau_pos", p.friction.tau_pos);
    p.friction.peak = fr.number("peak", p.friction.peak);
    static constexpr std::array laws{FrictionLaw::stick_slip, FrictionLaw::regularized};
    p.friction.law = parse_enum(fr.text("law", "stick_slip"), laws, fr.at("law"));
    p.friction.regularization_speed = fr.number("regularization_speed", p.friction.regularization_speed);
    p.friction.tau_scale = read_table(fr, "tau_scale", {});
    fr.finish();
  }
  if (const json* d = r.find("drive")) {
    Reader dr(*d, r.at("drive"));
    static constexpr std::array kinds{DriveKind::trapezoid, DriveKind::sine, DriveKind::constant};
    p.drive.kind = parse_enum(dr.text("kind", "trapezoid"), kinds, dr.at("kind"));
    if (const json* t = dr.find("trapezoid")) p.drive.trapezoid = trapezoid_read(*t, dr.at("trapezoid"));
    if (const json* s = dr.find("sine")) {
      Reader sr(*s, dr.at("sine"));
      p.drive.sine.amplitude = sr.number("amplitude", p.drive.sine.amplitude);
      p.drive.sine.frequency = sr.number("frequency", p.drive.sine.frequency);
      p.drive.sine.phase = sr.number("phase", p.drive.sine.phase);
      p.drive.sine.offset = sr.number("offset", p.drive.sine.offset);
      p.drive.sine.start_time = sr.number("start_time", p.drive.sine.start_time);
      sr.finish();
    }
    p.drive.constant = dr.number("constant", p.drive.constant);
    p.drive.scale = dr.number("scale", p.drive.scale);
    p.drive.ripple_amplitude = dr.number("ripple_amplitude", p.drive.ripple_amplitude);
    p.drive.ripple_frequency = dr.number("ripple_frequency", p.drive.ripple_frequency);
    dr.finish();
  }
  if (const json* d = r.find("disturbance")) p.disturbance = disturbance_read(*d, r.at("disturbance"));
  p.disturbance_frequency = r.number("disturbance_frequency", p.disturbance_frequency);
  p.disturbance_phase = r.number("disturbance_phase", p.disturbance_phase);
  r.finish();
  validate(p, path);
  return p;
}

json mode_to_json(const Mode& m) {
  json j = {{"name", m.name}, {"healthy", m.healthy}, {"bearing_tau", m.bearing_tau},
            {"disturbance", disturbance_json(m.disturbance)}};
  const Mode d;
  if (!m.bearing_tau_schedule.empty()) j["bearing_tau_schedule"] = table_json(m.bearing_tau_schedule);
  if (m.drive_scale != d.drive_scale) j["drive_scale"] = m.drive_scale;
  if (m.ripple_amplitude != d.ripple_amplitude || m.ripple_frequency != d.ripple_frequency) {
    j["ripple_amplitude"] = m.ripple_amplitude;
    j["ripple_frequency"] = m.ripple_frequency;
  }
  if (m.alpha_bias != d.alpha_bias) j["alpha_bias"] = m.alpha_bias;
  if (m.noise_scale != d.noise_scale) j["noise_scale"] = m.noise_scale;
  if (m.noise_growth != d.noise_growth) j["noise_growth"] = m.noise_growth;
  return j;
}

Mode mode_from_json(const json& j, std::string_view path_view) {
  std::string path(path_view);
  Reader r(j, path);
  Mode m;
  if (!r.find("name")) phm::detail::raise<invalid_argument>(path, ".name: is required");
  m.name = r.text("name", "");
  m.healthy = r.boolean("healthy", false);
  m.bearing_tau = r.number("bearing_tau", m.bearing_tau);
  m.bearing_tau_schedule = read_table(r, "bearing_tau_schedule", {});
  if (const json* d = r.find("disturbance")) m.disturbance = disturbance_read(*d, r.at("disturbance"));
  m.drive_scale = r.number("drive_scale", m.drive_scale);
  m.ripple_amplitude = r.number("ripple_amplitude", m.ripple_amplitude);
  m.ripple_frequency = r.number("ripple_frequency", m.ripple_frequency);
  m.alpha_bias = r.number("alpha_bias", m.alpha_bias);
  m.noise_scale = r.number("noise_scale", m.noise_scale);
  m.noise_growth = r.number("noise_growth", m.noise_growth);
  r.finish();
  validate(m, path);
  return m;
}

json modes_to_json(const std::vector<Mode>& modes) {
  json a = json::array();
  for (const auto& m : modes) a.push_back(mode_to_json(m));
  return a;
}

json modes_document(const std::vector<Mode>& modes) {
  return {{"format", "phm.modes"}, {"version", 1}, {"modes", modes_to_json(modes)}};
}

std::vector<Mode> modes_from_json(const json& j, std::string_view path_view) {
  const std::string path(path_view);
  const json* list = &j;
  if (j.is_object()) {
    (void)io::check_format(j, "phm.modes", 1, path);
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "format" && it.key() != "version" && it.key() != "modes" && it.key() != "source")
        phm::detail::raise<invalid_argument>(path, ".", it.key(),
                                             ": unknown key (known keys: format, version, source, modes)");
    if (!j.contains("modes")) phm::detail::raise<invalid_argument>(path, ".modes: is required");
    list = &j["modes"];
  }
  if (!list->is_array()) phm::detail::raise<invalid_argument>(path, ": must be an array of modes, got ", type_of(*list));
  std::vector<Mode> modes;
  for (std::size_t i = 0; i < list->size(); ++i)
    modes.push_back(mode_from_json((*list)[i], path + "[" + std::to_string(i) + "]"));
  validate(modes, path);
  return modes;
}

json scenario_to_json(const ScenarioOptions& o) {
  const IntegratorOptions& i = o.integrator;
  return {{"duration", o.duration},
          {"sample_rate", o.sample_rate},
          {"transient", o.transient},
          {"alpha_noise", o.alpha_noise},
          {"friction_jitter", o.friction_jitter},
          {"seed", o.seed},
          {"threads", o.threads},
          {"integrator",
           {{"abs_tol", i.abs_tol},
            {"rel_tol", i.rel_tol},
            {"max_step", i.max_step},
            {"initial_step", i.initial_step},
            {"event_tol", i.event_tol},
            {"max_steps", i.max_steps},
            {"fixed_step", i.fixed_step}}}};
}

ScenarioOptions scenario_from_json(const json& j, std::string_view path_view) {
  const std::string path(path_view);
  Reader r(j, path);
  ScenarioOptions o;
  o.duration = r.number("duration", o.duration);
  o.sample_rate = r.number("sample_rate", o.sample_rate);
  o.transient = r.number("transient", o.transient);
  o.alpha_noise = r.number("alpha_noise", o.alpha_noise);
  o.friction_jitter = r.number("friction_jitter", o.friction_jitter);
  o.seed = r.seed("seed", o.seed);
  const std::uint64_t threads = r.seed("threads", o.threads);
  if (threads > 4096) phm::detail::raise<invalid_argument>(r.at("threads"), ": must be at most 4096, got ", threads);
  o.threads = static_cast<unsigned>(threads);
  if (const json* ij = r.find("integrator")) {
    Reader ir(*ij, r.at("integrator"));
    IntegratorOptions& i = o.integrator;
    i.abs_tol = ir.number("abs_tol", i.abs_tol);
    i.rel_tol = ir.number("rel_tol", i.rel_tol);
    i.max_step = ir.number("max_step", i.max_step);
    i.initial_step = ir.number("initial_step", i.initial_step);
    i.event_tol = ir.number("event_tol", i.event_tol);
    i.max_steps = ir.seed("max_steps", i.max_steps);
    i.fixed_step = ir.number("fixed_step", i.fixed_step);
    ir.finish();
  }
  r.finish();
  validate(o, path);
  return o;
}

Config config_from_json(const json& doc) {
  if (!doc.is_object()) phm::detail::raise<invalid_argument>("config: must be a JSON object, got ", type_of(doc));
  Config c;
  if (doc.contains("drivetrain")) c.drivetrain = drivetrain_from_json(doc["drivetrain"], "drivetrain");
  if (doc.contains("modes")) c.modes = modes_from_json(doc["modes"], "modes");
  if (doc.contains("scenario")) c.scenario = scenario_from_json(doc["scenario"], "scenario");
  return c;
}

json config_to_json(const Config& c) {
  return {{"drivetrain", drivetrain_to_json(c.drivetrain)},
          {"modes", modes_to_json(c.modes)},
          {"scenario", scenario_to_json(c.scenario)}};
}

}  // namespace phm::dynamics
