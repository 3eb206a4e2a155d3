// The "phm.dynamics.model" JSON format (include/phm/dynamics/model_json.hpp). Both directions
// and the checks visit the one field table per type in detail/component_fields.hpp.
#include <phm/dynamics/model_json.hpp>

#include <phm/dynamics/detail/component_fields.hpp>
#include <phm/dynamics/json.hpp>
#include <phm/io.hpp>

#include <cstdint>
#include <string>
#include <utility>

namespace phm::dynamics::rotational {

using nlohmann::json;
using detail::Rule;

namespace {

constexpr std::string_view format_name = "phm.dynamics.model";

// ---- Signal blocks: their field tables (MSL Blocks.Sources parameters) ---------------------

template <class V> void signal_fields(Constant<double>& s, V& v) { v.number("value", s.value, Rule::finite); }
template <class V> void signal_fields(Step<double>& s, V& v) {
  v.number("height", s.height, Rule::finite);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(Ramp<double>& s, V& v) {
  v.number("height", s.height, Rule::finite);
  v.number("duration", s.duration, Rule::non_negative);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(Sine<double>& s, V& v) {
  v.number("amplitude", s.amplitude, Rule::finite);
  v.number("frequency", s.frequency, Rule::finite);
  v.number("phase", s.phase, Rule::finite);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(ExpSine<double>& s, V& v) {
  v.number("amplitude", s.amplitude, Rule::finite);
  v.number("frequency", s.frequency, Rule::finite);
  v.number("phase", s.phase, Rule::finite);
  v.number("damping", s.damping, Rule::finite);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(Trapezoid<double>& s, V& v) {
  v.number("amplitude", s.amplitude, Rule::finite);
  v.number("rising", s.rising, Rule::non_negative);
  v.number("width", s.width, Rule::non_negative);
  v.number("falling", s.falling, Rule::non_negative);
  v.number("period", s.period, Rule::positive);
  v.integer("nperiod", s.nperiod);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(Pulse<double>& s, V& v) {
  v.number("amplitude", s.amplitude, Rule::finite);
  v.number("width", s.width, Rule::positive);
  v.number("period", s.period, Rule::positive);
  v.integer("nperiod", s.nperiod);
  v.number("offset", s.offset, Rule::finite);
  v.number("start_time", s.start_time, Rule::finite);
}
template <class V> void signal_fields(TableSignal& s, V& v) { v.rows("table", s.rows); }

template <class T> constexpr std::string_view signal_type();
template <> constexpr std::string_view signal_type<Constant<double>>() { return "Constant"; }
template <> constexpr std::string_view signal_type<Step<double>>() { return "Step"; }
template <> constexpr std::string_view signal_type<Ramp<double>>() { return "Ramp"; }
template <> constexpr std::string_view signal_type<Sine<double>>() { return "Sine"; }
template <> constexpr std::string_view signal_type<ExpSine<double>>() { return "ExpSine"; }
template <> constexpr std::string_view signal_type<Trapezoid<double>>() { return "Trapezoid"; }
template <> constexpr std::string_view signal_type<Pulse<double>>() { return "Pulse"; }
template <> constexpr std::string_view signal_type<TableSignal>() { return "Table"; }

// ---- Visitors ------------------------------------------------------------------------------

/// JSON → value: every field optional (the C++ default), unknown keys refused by finish().
struct Reader {
  io::JsonReader& r;
  std::string component;               // for check messages
  ComponentSpec* spec = nullptr;       // where signal descriptions go
  void number(const std::string& key, double& x, Rule rule) {
    x = r.number(key, x);
    detail::check_rule(component, key, x, rule);
  }
  void integer(const std::string& key, int& x) { x = static_cast<int>(r.integer(key, x, -1'000'000'000, 1'000'000'000)); }
  void boolean(const std::string& key, bool& x) { x = r.boolean(key, x); }
  void rows(const std::string& key, TimeTable& t) {
    if (const json* v = r.find(key)) t = time_table_from_json(*v, r.at(key));
  }
  void table(const std::string& key, TimeTable& t) {
    rows(key, t);
    detail::Checker{component}.table(key, t);
  }
  void signal(const std::string& key, Signal& s);
};

/// value → JSON (every field).
struct Writer {
  json& j;
  const ComponentSpec* spec = nullptr;
  std::string component;
  void number(const std::string& key, double x, Rule) { j[key] = x; }
  void integer(const std::string& key, int x) { j[key] = x; }
  void boolean(const std::string& key, bool x) { j[key] = x; }
  void rows(const std::string& key, const TimeTable& t) { j[key] = time_table_to_json(t); }
  void table(const std::string& key, const TimeTable& t) { j[key] = time_table_to_json(t); }
  void signal(const std::string& key, const Signal&);
};

/// Sets the Signal members of a component from its descriptions.
struct SignalSetter {
  const ComponentSpec& spec;
  void number(const std::string&, double, Rule) {}
  void boolean(const std::string&, bool) {}
  void table(const std::string&, const TimeTable&) {}
  void signal(const std::string& key, Signal& s) {
    if (const auto it = spec.signals.find(key); it != spec.signals.end()) s = make_signal(it->second);
  }
};

json signal_to_json(const SignalSpec& spec) {
  return std::visit(
      [](auto block) -> json {
        using B = decltype(block);
        if constexpr (std::is_same_v<B, Constant<double>>) {
          return block.value;  // a plain number is a constant signal
        } else {
          json j = {{"type", std::string(signal_type<B>())}};
          Writer w{j, nullptr, {}};
          signal_fields(block, w);
          return j;
        }
      },
      spec);
}

template <std::size_t I = 0>
SignalSpec signal_of_type(const std::string& type, const json& j, const std::string& where) {
  if constexpr (I == std::variant_size_v<SignalSpec>) {
    phm::detail::raise<invalid_argument>(where, ".type: unknown signal type \"", type,
                                         "\" (expected one of: Constant, Step, Ramp, Sine, ExpSine, Trapezoid, Pulse, Table)");
  } else {
    using B = std::variant_alternative_t<I, SignalSpec>;
    if (type != signal_type<B>()) return signal_of_type<I + 1>(type, j, where);
    io::JsonReader r(j, where);
    (void)r.text("type", "");
    B block{};
    Reader reader{r, where};
    signal_fields(block, reader);
    r.finish();
    return block;
  }
}

SignalSpec signal_from_json(const json& j, const std::string& where) {
  if (j.is_number()) {
    const double x = j.get<double>();
    detail::check_rule(where, "value", x, Rule::finite);
    return Constant<double>{x};
  }
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    phm::detail::raise<invalid_argument>(where, ": a signal must be a number or an object with a \"type\", got ", io::JsonReader::shown(j));
  return signal_of_type(j["type"].get<std::string>(), j, where);
}

void Reader::signal(const std::string& key, Signal& s) {
  const json* v = r.find(key);
  SignalSpec parsed = v ? signal_from_json(*v, r.at(key)) : SignalSpec{Constant<double>{s(0.0)}};  // defaults are constants
  s = make_signal(parsed);
  spec->signals[key] = std::move(parsed);
}

void Writer::signal(const std::string& key, const Signal&) {
  const auto it = spec->signals.find(key);
  if (it == spec->signals.end())
    phm::detail::raise<invalid_argument>(component, ".", key, ": a user-supplied signal cannot be written to a model file");
  j[key] = signal_to_json(it->second);
}

template <class T> std::string_view type_name() { return detail::Describe<T>::type; }

template <std::size_t I = 0>
ComponentValue component_of_type(const std::string& type, io::JsonReader& r, ComponentSpec& spec, const std::string& where) {
  if constexpr (I == std::variant_size_v<ComponentValue>) {
    std::string all;
    [&]<std::size_t... K>(std::index_sequence<K...>) {
      ((all += (K == 0 ? "" : ", ") + std::string(type_name<std::variant_alternative_t<K, ComponentValue>>())), ...);
    }(std::make_index_sequence<std::variant_size_v<ComponentValue>>{});
    phm::detail::raise<invalid_argument>(where, ".type: unknown component type \"", type, "\" (expected one of: ", all, ")");
  } else {
    using T = std::variant_alternative_t<I, ComponentValue>;
    if (type != type_name<T>()) return component_of_type<I + 1>(type, r, spec, where);
    T value{};
    value.name = r.text("name", "");
    if (value.name.empty()) phm::detail::raise<invalid_argument>(r.at("name"), ": every component needs a non-empty name");
    Reader reader{r, value.name, &spec};
    detail::fields(value, reader);
    return value;
  }
}

/// Flange `port` of a component of type T as the Model's Part names it.
template <class T> Flange flange_of(const Part& part, std::string_view port, bool& found) {
  const auto& ports = detail::Describe<T>::ports;
  for (std::size_t k = 0; k < ports.size(); ++k) {
    if (ports[k] != port) continue;
    found = true;
    if (port == "support" || port == "carrier") return part.support;
    return k == 0 ? part.a : part.b;
  }
  found = false;
  return {};
}

std::string port_list(const ComponentValue& v) {
  return std::visit(
      [](const auto& c) {
        std::string all;
        for (const auto p : detail::Describe<std::decay_t<decltype(c)>>::ports) all += (all.empty() ? "" : ", ") + std::string(p);
        return all;
      },
      v);
}

json options_json(const Options& o) {
  return {{"duration", o.duration},         {"sample_rate", o.sample_rate}, {"abs_tol", o.abs_tol},
          {"rel_tol", o.rel_tol},           {"max_step", o.max_step},       {"initial_step", o.initial_step},
          {"event_tol", o.event_tol},       {"max_steps", o.max_steps},     {"track_energy", o.track_energy}};
}

Options options_read(const json& j, const std::string& where) {
  io::JsonReader r(j, where);
  Options o;
  o.duration = r.number("duration", o.duration, 0);
  o.sample_rate = r.positive("sample_rate", o.sample_rate);
  o.abs_tol = r.positive("abs_tol", o.abs_tol);
  o.rel_tol = r.positive("rel_tol", o.rel_tol);
  o.max_step = r.positive("max_step", o.max_step);
  o.initial_step = r.positive("initial_step", o.initial_step);
  o.event_tol = r.positive("event_tol", o.event_tol);
  o.max_steps = static_cast<std::size_t>(r.integer("max_steps", static_cast<std::int64_t>(o.max_steps), 1));
  o.track_energy = r.boolean("track_energy", o.track_energy);
  r.finish();
  return o;
}

}  // namespace

Signal make_signal(const SignalSpec& spec) {
  return std::visit(
      [](const auto& block) -> Signal {
        if constexpr (std::is_same_v<std::decay_t<decltype(block)>, TableSignal>) return table_signal(block.rows);
        else return Signal(block);
      },
      spec);
}

ComponentSpec component_from_json(const json& j, std::string_view path) {
  const std::string where(path);
  io::JsonReader r(j, where);
  const std::string type = r.text("type", "");
  if (type.empty()) phm::detail::raise<invalid_argument>(r.at("type"), ": every component needs a \"type\"");
  ComponentSpec spec;
  spec.value = component_of_type(type, r, spec, where);
  r.finish();
  return spec;
}

json component_to_json(const ComponentSpec& spec) {
  return std::visit(
      [&](auto c) {
        using T = decltype(c);
        json j = {{"type", std::string(type_name<T>())}, {"name", c.name}};
        Writer w{j, &spec, c.name};
        detail::fields(c, w);
        return j;
      },
      spec.value);
}

Model ModelFile::build() const {
  Model m;
  std::map<std::string, std::pair<Part, const ComponentValue*>> parts;
  for (const ComponentSpec& spec : components) {
    std::visit(
        [&](auto c) {
          SignalSetter setter{spec};
          detail::fields(c, setter);
          const std::string name = c.name;
          parts[name] = {m.add(std::move(c)), &spec.value};
        },
        spec.value);
  }
  for (std::size_t i = 0; i < connections.size(); ++i) {
    std::array<Flange, 2> ends{};
    for (std::size_t e = 0; e < 2; ++e) {
      const std::string& text = connections[i][e];
      const std::string where = "connections[" + std::to_string(i) + "][" + std::to_string(e) + "]";
      const auto dot = text.rfind('.');
      if (dot == std::string::npos)
        phm::detail::raise<invalid_argument>(where, ": must be \"component.flange\", got \"", text, "\"");
      const std::string name = text.substr(0, dot), port = text.substr(dot + 1);
      const auto it = parts.find(name);
      if (it == parts.end()) phm::detail::raise<invalid_argument>(where, ": no component named \"", name, "\"");
      bool found = false;
      ends[e] = std::visit([&](const auto& c) { return flange_of<std::decay_t<decltype(c)>>(it->second.first, port, found); },
                           *it->second.second);
      if (!found)
        phm::detail::raise<invalid_argument>(where, ": ", name, " has no flange \"", port, "\" (flanges: ", port_list(*it->second.second), ")");
    }
    m.connect(ends[0], ends[1]);
  }
  m.validate();
  return m;
}

ModelFile model_from_json(const json& doc, std::string_view path) {
  const std::string where(path);
  io::JsonReader r(doc, where);
  const std::string format = r.text("format", "");
  if (format != format_name)
    phm::detail::raise<invalid_argument>(r.at("format"), ": must be \"", format_name, "\", got \"", format, "\"");
  const auto version = r.integer("version", 0);
  if (version != 1) phm::detail::raise<invalid_argument>(r.at("version"), ": only version 1 is known, got ", version);
  ModelFile file;
  const json* components = r.find("components");
  if (!components || !components->is_array() || components->empty())
    phm::detail::raise<invalid_argument>(r.at("components"), ": must be a non-empty array of components");
  for (std::size_t i = 0; i < components->size(); ++i)
    file.components.push_back(component_from_json((*components)[i], r.at("components") + "[" + std::to_string(i) + "]"));
  if (const json* c = r.find("connections")) {
    if (!c->is_array()) phm::detail::raise<invalid_argument>(r.at("connections"), ": must be an array of [flange, flange] pairs");
    for (std::size_t i = 0; i < c->size(); ++i) {
      const json& pair = (*c)[i];
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string())
        phm::detail::raise<invalid_argument>(r.at("connections"), "[", i, "]: must be a pair of \"component.flange\" strings, got ",
                                             io::JsonReader::shown(pair));
      file.connections.push_back({pair[0].get<std::string>(), pair[1].get<std::string>()});
    }
  }
  if (const json* e = r.find("experiment")) file.options = options_read(*e, r.at("experiment"));
  file.outputs = r.texts("outputs", {});
  r.finish();
  (void)file.build();  // unknown flanges, unconnected flanges, over-determined housings: refused now
  return file;
}

json model_to_json(const ModelFile& model) {
  json components = json::array();
  for (const auto& c : model.components) components.push_back(component_to_json(c));
  json connections = json::array();
  for (const auto& [a, b] : model.connections) connections.push_back({a, b});
  return {{"format", std::string(format_name)}, {"version", 1},
          {"components", components},           {"connections", connections},
          {"experiment", options_json(model.options)}, {"outputs", model.outputs}};
}

}  // namespace phm::dynamics::rotational
