// The "phm.dynamics.model" JSON format: MSL examples shipped as model files give bit-identical
// results to their C++ builders; exact round trips; the component contract (every type, driven
// by its field table): every key written, read back equal, unknown keys and bad values refused
// with the component and key named; bad models refused naming the component or connection.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/dynamics/detail/component_fields.hpp>
#include <phm/io.hpp>

#include <cstring>
#include <fstream>
#include <string>

namespace rot = phm::dynamics::rotational;
using nlohmann::json;

namespace {

json read_file(const std::string& name) {
  std::ifstream in(std::string(PHM_TEST_DATA_DIR) + "/../../examples/msl/" + name + ".json");
  REQUIRE(in.good());
  return json::parse(in);
}

std::string error_of(const json& doc) {
  try {
    (void)rot::model_from_json(doc);
  } catch (const phm::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

/// A small valid model document around one component JSON object `c` (connected as needed).
json doc_with(std::vector<json> components, std::vector<std::array<std::string, 2>> connections) {
  json c = json::array(), k = json::array();
  for (auto& x : components) c.push_back(std::move(x));
  for (const auto& [a, b] : connections) k.push_back(json::array({a, b}));
  return {{"format", "phm.dynamics.model"}, {"version", 1}, {"components", c}, {"connections", k}};
}

/// Sets every field to a valid value different from the default (per rule), signals to a Sine.
struct Perturb {
  rot::ComponentSpec& spec;
  double k = 0;
  void number(const std::string&, double& x, rot::detail::Rule rule) {
    using R = rot::detail::Rule;
    k += 1;
    switch (rule) {
      case R::finite: x = 0.25 + k; break;
      case R::non_negative: x = 0.5 + k; break;
      case R::positive: x = 1.5 + k; break;
      case R::non_zero: x = -2.5 - k; break;
      case R::at_least_one: x = 1.25 + k; break;
      case R::efficiency: x = 0.75 - 0.01 * k; break;
    }
  }
  void boolean(const std::string&, bool& b) { b = !b; }
  void table(const std::string&, phm::dynamics::TimeTable& t) { t = {{0.0, 0.3}, {1.0, 0.4 + k}}; }
  void signal(const std::string& key, rot::Signal&) {
    spec.signals[key] = phm::dynamics::Sine<double>{2.0 + k, 3.0, 0.5, 0.1, 0.2};
  }
};

/// Collects (key, rule) of the numeric fields.
struct Keys {
  std::vector<std::pair<std::string, rot::detail::Rule>> numbers;
  std::vector<std::string> all;
  void number(const std::string& key, double&, rot::detail::Rule rule) {
    numbers.emplace_back(key, rule);
    all.push_back(key);
  }
  void boolean(const std::string& key, bool&) { all.push_back(key); }
  void table(const std::string& key, phm::dynamics::TimeTable&) { all.push_back(key); }
  void signal(const std::string& key, rot::Signal&) { all.push_back(key); }
};

template <std::size_t I = 0>
void contract_for_every_type() {
  if constexpr (I < std::variant_size_v<rot::ComponentValue>) {
    using T = std::variant_alternative_t<I, rot::ComponentValue>;
    const std::string type(rot::detail::Describe<T>::type);
    INFO("component type " << type);
    rot::ComponentSpec spec;
    T value{};
    value.name = "the_" + type;
    Perturb perturb{spec};
    rot::detail::fields(value, perturb);
    spec.value = value;
    Keys keys;
    rot::detail::fields(value, keys);
    // Every key of the table is written; reading it back and writing again is exact.
    const json j = rot::component_to_json(spec);
    for (const auto& key : keys.all) CHECK(j.contains(key));
    CHECK(j.size() == keys.all.size() + 2);  // + type, name
    const json again = rot::component_to_json(rot::component_from_json(j, "c"));
    CHECK(again == j);
    CHECK(again.dump() == j.dump());
    // Unknown keys are refused naming the key.
    json bogus = j;
    bogus["bogus"] = 1;
    try {
      (void)rot::component_from_json(bogus, "components[0]");
      FAIL("unknown key accepted");
    } catch (const phm::invalid_argument& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains("bogus"));
    }
    // Every ruled number is checked, naming component and key.
    for (const auto& [key, rule] : keys.numbers) {
      using R = rot::detail::Rule;
      if (rule == R::finite) continue;  // JSON cannot carry a non-finite number
      json bad = j;
      bad[key] = rule == R::non_negative ? -1.0 : rule == R::at_least_one ? 0.5 : rule == R::efficiency ? 1.5 : 0.0;
      try {
        (void)rot::component_from_json(bad, "components[0]");
        FAIL("bad " << key << " accepted");
      } catch (const phm::invalid_argument& e) {
        CHECK_THAT(std::string(e.what()), Catch::Contains(value.name + "." + key));
      }
    }
    contract_for_every_type<I + 1>();
  }
}

bool bit_identical(const rot::Result& a, const rot::Result& b) {
  if (a.names != b.names || a.values.rows() != b.values.rows() || a.values.cols() != b.values.cols()) return false;
  for (phm::Index i = 0; i < a.values.rows(); ++i)
    for (phm::Index c = 0; c < a.values.cols(); ++c)
      if (std::memcmp(&a.values(i, c), &b.values(i, c), sizeof(double)) != 0) return false;
  return a.events.size() == b.events.size();
}

}  // namespace

TEST_CASE("model files: the MSL examples in JSON give bit-identical results to the C++ builders", "[dynamics][json]") {
  for (const rot::msl::Example& e : {rot::msl::first(), rot::msl::coupled_clutches(), rot::msl::one_way_clutch(),
                                     rot::msl::lossy_gear_demo1()}) {
    INFO(e.name);
    const rot::ModelFile file = rot::model_from_json(read_file(e.name));
    CHECK(file.options.duration == e.options.duration);
    CHECK(file.options.sample_rate == e.options.sample_rate);
    CHECK(file.outputs == e.signals);
    const rot::Result from_json = rot::simulate(file.build(), file.options);
    const rot::Result from_cpp = rot::simulate(e.model, e.options);
    REQUIRE(from_json.status == phm::dynamics::Status::ok);
    CHECK(bit_identical(from_json, from_cpp));
    // Round trip: written back and read again, the document and the results are unchanged.
    const json written = rot::model_to_json(file);
    const rot::ModelFile reread = rot::model_from_json(written);
    CHECK(rot::model_to_json(reread) == written);
    CHECK(bit_identical(rot::simulate(reread.build(), reread.options), from_cpp));
  }
}

TEST_CASE("model files: the contract of every component type (field table, JSON round trip, checks)",
          "[dynamics][json][contract]") {
  contract_for_every_type();
}

TEST_CASE("model files: bad models are refused naming the component, key or connection", "[dynamics][json][errors]") {
  const json inertia = {{"type", "Inertia"}, {"name", "shaft"}, {"J", 1}};
  const json fixed = {{"type", "Fixed"}, {"name", "ground"}};
  CHECK_THAT(error_of(doc_with({{{"type", "Inertia"}, {"name", "heavy"}, {"J", -1}}}, {})),
             Catch::Contains("heavy.J") && Catch::Contains("non-negative"));
  CHECK_THAT(error_of(doc_with({inertia, {{"type", "IdealGear"}, {"name", "box"}, {"ratio", 0}}, fixed},
                               {{"shaft.flange_b", "box.flange_a"}, {"box.flange_b", "ground.flange"}})),
             Catch::Contains("box.ratio"));
  CHECK_THAT(error_of(doc_with({{{"type", "ElastoBacklash"}, {"name", "gap"}, {"b", -0.1}}}, {})),
             Catch::Contains("gap.b"));
  CHECK_THAT(error_of(doc_with({inertia, {{"type", "Spring"}, {"name", "dangling"}, {"c", 1}}},
                               {{"shaft.flange_b", "dangling.flange_a"}})),
             Catch::Contains("dangling.flange_b") && Catch::Contains("not connected"));
  // Two housings closing a loop through one rigid inertia.
  CHECK_THAT(error_of(doc_with({fixed, inertia, {{"type", "Fixed"}, {"name", "ground2"}}},
                               {{"ground.flange", "shaft.flange_a"}, {"shaft.flange_b", "ground2.flange"}})),
             Catch::Contains("ground") && Catch::Contains("ground2") && Catch::Contains("two Fixed"));
  CHECK_THAT(error_of(doc_with({{{"type", "Flywheel"}, {"name", "f"}}}, {})),
             Catch::Contains("components[0].type") && Catch::Contains("Flywheel") && Catch::Contains("LossyGear"));
  CHECK_THAT(error_of(doc_with({{{"type", "Inertia"}, {"name", "shaft"}, {"mass", 1}}}, {})),
             Catch::Contains("components[0].mass") && Catch::Contains("unknown key"));
  CHECK_THAT(error_of(doc_with({inertia, fixed}, {{"shaft.flange_c", "ground.flange"}})),
             Catch::Contains("connections[0][0]") && Catch::Contains("flange_c") && Catch::Contains("flange_a, flange_b"));
  CHECK_THAT(error_of(doc_with({inertia, fixed}, {{"shaft.flange_a", "nothing.flange"}})),
             Catch::Contains("connections[0][1]") && Catch::Contains("nothing"));
  CHECK_THAT(error_of(doc_with({{{"type", "Torque"}, {"name", "t"}, {"tau", json::object({{"type", "Saw"}})}}}, {})),
             Catch::Contains("t.tau") || Catch::Contains("components[0].tau"));
  json wrong = doc_with({inertia}, {});
  wrong["format"] = "phm.modes";
  CHECK_THAT(error_of(wrong), Catch::Contains("model.format"));
  json experiment = doc_with({inertia}, {});
  experiment["experiment"] = {{"sample_rate", 0}};
  CHECK_THAT(error_of(experiment), Catch::Contains("model.experiment.sample_rate"));
}
