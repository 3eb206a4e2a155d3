// JSON reading and writing for phm::dynamics (see include/phm/dynamics/json.hpp): both
// directions visit the field tables of detail/config_fields.hpp, which validation shares.
#include <phm/dynamics/json.hpp>

#include <phm/dynamics/detail/config_fields.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace phm::dynamics {

using nlohmann::json;

using detail::Count;
using detail::Range;
using detail::TableRule;

namespace {

std::string type_of(const json& j) { return j.is_null() ? "null" : j.type_name(); }

/// The shared configuration reader (unknown keys rejected, key named in every message).
using Reader = io::JsonReader;

template <class Enum, std::size_t N>
Enum parse_enum(const std::string& s, const std::array<Enum, N>& values, const std::string& where) {
  std::string list;
  for (const Enum v : values) {
    if (to_string(v) == s) return v;
    list += (list.empty() ? "" : ", ") + std::string(to_string(v));
  }
  phm::detail::raise<invalid_argument>(where, ": unknown value \"", s, "\" (expected one of: ", list, ")");
}

template <class T> void read_object(const json& j, const std::string& path, T& object);
template <class T> json write_object(const T& object, std::string_view noun);

/// JSON → value through the field tables: an absent key keeps the member's current value (the
/// documented default), a present one is type-checked; the ranges are checked afterwards by
/// validate() on the whole object, the unknown keys refused by finish().
struct FieldReader {
  Reader& r;
  void number(const char* key, double& x, Range, bool) { x = r.number(key, x); }
  void whole(const char* key, int& x) {
    const double n = r.number(key, x);
    if (n != std::floor(n) || std::abs(n) > 1e9) phm::detail::raise<invalid_argument>(r.at(key), ": must be an integer, got ", n);
    x = static_cast<int>(n);
  }
  template <class U> void count(const char* key, U& x, Count limits) {
    const std::uint64_t n = r.seed(key, x);
    detail::check_count(r.at(key), n, limits);  // before the cast to a narrower U
    x = static_cast<U>(n);
  }
  void boolean(const char* key, bool& x) { x = r.boolean(key, x); }
  void name(const char* key, std::string& s) {
    if (!r.find(key)) phm::detail::raise<invalid_argument>(r.at(key), ": is required");
    s = r.text(key, "");
  }
  template <class E, std::size_t N> void choice(const char* key, E& x, const std::array<E, N>& readable) {
    if (r.find(key)) x = parse_enum(r.text(key, ""), readable, r.at(key));
  }
  void table(const char* key, TimeTable& t, TableRule, bool) {
    if (const json* v = r.find(key)) t = time_table_from_json(*v, r.at(key));
  }
  template <class T> void object(const char* key, T& sub, bool) {
    if (const json* v = r.find(key)) read_object(*v, r.at(key), sub);
  }
  template <class F> void callable(const char*, F&, bool) {}             // never in a file
  void instants(const char*, std::vector<double>&) {}                    // never in a file
};

/// value → JSON through the field tables: the fields marked written.
struct FieldWriter {
  json& j;
  std::string_view noun;  // "drive", "disturbance": names a kind that cannot be written
  void number(const char* key, double x, Range, bool written) {
    if (written) j[key] = x;
  }
  void whole(const char* key, int x) { j[key] = x; }
  template <class U> void count(const char* key, U x, Count) { j[key] = x; }
  void boolean(const char* key, bool x) { j[key] = x; }
  void name(const char* key, const std::string& s) { j[key] = s; }
  template <class E, std::size_t N> void choice(const char* key, E x, const std::array<E, N>& readable) {
    if (std::find(readable.begin(), readable.end(), x) == readable.end())
      phm::detail::raise<invalid_argument>("phm::dynamics: a custom ", noun, " (user callable) cannot be written to JSON");
    j[key] = std::string(to_string(x));
  }
  void table(const char* key, const TimeTable& t, TableRule, bool written) {
    if (written) j[key] = time_table_to_json(t);
  }
  template <class T> void object(const char* key, const T& sub, bool written) {
    if (written) j[key] = write_object(sub, key);
  }
  template <class F> void callable(const char*, const F&, bool) {}
  void instants(const char*, const std::vector<double>&) {}
};

template <class T> void read_object(const json& j, const std::string& path, T& object) {
  Reader r(j, path);
  FieldReader reader{r};
  detail::fields(object, reader);
  r.finish();
}

template <class T> json write_object(const T& object, std::string_view noun) {
  json j = json::object();
  FieldWriter writer{j, noun};
  detail::fields(object, writer);
  return j;
}

/// Read a whole object of type T at `path` and validate it.
template <class T> T from_json(const json& j, std::string_view path_view) {
  const std::string path(path_view);
  T object;
  read_object(j, path, object);
  validate(object, path);
  return object;
}

}  // namespace

TimeTable time_table_from_json(const json& v, const std::string& where) {
  if (!v.is_array()) phm::detail::raise<invalid_argument>(where, ": must be an array of [x, y] pairs, got ", Reader::shown(v));
  TimeTable t;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& row = v[i];
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      phm::detail::raise<invalid_argument>(where, "[", i, "]: must be a pair of numbers [x, y], got ", Reader::shown(row));
    t.push_back({row[0].get<double>(), row[1].get<double>()});
  }
  return t;
}

json time_table_to_json(const TimeTable& t) {
  json a = json::array();
  for (const auto& r : t) a.push_back({r[0], r[1]});
  return a;
}

json drivetrain_to_json(const Drivetrain& p) { return write_object(p, "drivetrain"); }
Drivetrain drivetrain_from_json(const json& j, std::string_view path) { return from_json<Drivetrain>(j, path); }

json mode_to_json(const Mode& m) { return write_object(m, "mode"); }
Mode mode_from_json(const json& j, std::string_view path) { return from_json<Mode>(j, path); }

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

json scenario_to_json(const ScenarioOptions& o) { return write_object(o, "scenario"); }
ScenarioOptions scenario_from_json(const json& j, std::string_view path) { return from_json<ScenarioOptions>(j, path); }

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
