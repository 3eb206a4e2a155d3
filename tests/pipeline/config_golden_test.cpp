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
