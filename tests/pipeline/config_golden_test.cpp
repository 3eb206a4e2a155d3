// The configuration writer prints the same bytes as before the field tables (goldens recorded
// by tests/data/pipeline/config_golden/make_golden.sh), and reading its own output back is a
// fixed point: config → JSON → config → JSON gives the same text.
#include <phm/pipeline.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("pipeline config JSON is byte-identical to the recorded goldens", "[pipeline][config][golden]") {
  const std::string dir = std::string(PHM_TEST_DATA_DIR) + "/pipeline/config_golden/";
  for (const char* name : {"default", "sine_exp", "constant_schedule", "trapezoid_constant"}) {
    INFO(name);
    const auto config = phm::pipeline::config_from_json(nlohmann::json::parse(slurp(dir + name + ".json")));
    const std::string text = phm::pipeline::config_to_json(config).dump(2) + "\n";
    CHECK(text == slurp(dir + name + ".golden"));
    const auto again = phm::pipeline::config_from_json(nlohmann::json::parse(text));
    CHECK(phm::pipeline::config_to_json(again).dump(2) + "\n" == text);
  }
}

namespace {

/// Every key of every object of `doc` (arrays of objects included) given a value of the wrong
/// JSON type must be refused with its dotted path in the message; every object must refuse an
/// unknown key. Returns the number of keys checked.
std::size_t check_every_key(const nlohmann::json& doc, const nlohmann::json::json_pointer& at, const std::string& path) {
  using nlohmann::json;
  std::size_t checked = 0;
  const json& node = doc[at];
  if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) checked += check_every_key(doc, at / i, path + "[" + std::to_string(i) + "]");
    return checked;
  }
  if (!node.is_object()) return 0;
  const std::string prefix = path.empty() ? "" : path + ".";
  json unknown = doc;
  unknown[at]["zz_unknown"] = 1;
  CHECK_THROWS_WITH(phm::pipeline::config_from_json(unknown), Catch::Contains(prefix + "zz_unknown: unknown key"));
  for (const auto& [key, value] : node.items()) {
    if (path.empty() && (key == "format" || key == "version")) continue;  // io::check_format's own messages
    INFO(prefix + key);
    json bad = doc;
    bad[at / key] = value.is_string() ? json(1) : json("x");
    CHECK_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains(prefix + key + ":"));
    ++checked;
    checked += check_every_key(doc, at / key, prefix + key);
  }
  return checked;
}

}  // namespace

TEST_CASE("pipeline config: every key of every section is type-checked and named, unknown keys refused",
          "[pipeline][config][unit]") {
  const std::string dir = std::string(PHM_TEST_DATA_DIR) + "/pipeline/config_golden/";
  // sine_exp.json sets every key of the document to a non-default value (its golden proves the round trip)
  const auto doc = phm::pipeline::config_to_json(
      phm::pipeline::config_from_json(nlohmann::json::parse(slurp(dir + "sine_exp.json"))));
  const std::size_t checked = check_every_key(doc, nlohmann::json::json_pointer(), "");
  CHECK(checked >= 127);  // the keys of the document when this test was written: the walk is not vacuous
}
