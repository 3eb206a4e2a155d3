// The indicator readers name the key and element of a value of the wrong type (issue: hostile
// input, "messages naming the file and key"), instead of nlohmann's bare type_error.
#include <phm/health.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

namespace {
nlohmann::json mahalanobis_doc() {
  return {{"format", "phm.health.mahalanobis"},
          {"version", 1},
          {"standardizer", nullptr},
          {"location_", {0.0, 1.0}},
          {"covariance_", {{1.0, 0.0}, {0.0, 2.0}}}};
}
}  // namespace

TEST_CASE("a Mahalanobis indicator file with a bad element names it", "[health][json]") {
  using phm::health::indicator_from_json;
  REQUIRE_NOTHROW(indicator_from_json(mahalanobis_doc()));

  auto doc = mahalanobis_doc();
  doc["location_"][1] = "one";
  REQUIRE_THROWS_AS(indicator_from_json(doc), phm::invalid_argument);
  REQUIRE_THROWS_WITH(indicator_from_json(doc), Catch::Contains("location_[1]: must be a number, got \"one\""));

  doc = mahalanobis_doc();
  doc["covariance_"][0][1] = true;
  REQUIRE_THROWS_WITH(indicator_from_json(doc), Catch::Contains("covariance_[0][1]: must be a number, got true"));

  doc = mahalanobis_doc();
  doc["covariance_"][1] = 2.0;
  REQUIRE_THROWS_WITH(indicator_from_json(doc), Catch::Contains("covariance_[1]: must be an array of numbers, got 2.0"));

  doc = mahalanobis_doc();
  doc["location_"] = {{"a", 1}};
  REQUIRE_THROWS_WITH(indicator_from_json(doc), Catch::Contains("location_: must be an array of numbers, got an object with 1 keys"));
}
