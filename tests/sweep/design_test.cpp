// phm::sweep designs: the issue's form as written, expansion order, dotted paths, Latin-hypercube
// strata, the echo read back, and the errors that name their key.
#include <phm/sweep.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using nlohmann::json;
using phm::sweep::Design;
using phm::sweep::design_from_json;

namespace {

std::string error_of(const json& doc) {
  try {
    (void)design_from_json(doc);
  } catch (const phm::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the documented form works as written", "[sweep]") {
  const auto doc = json::parse(R"({"format": "phm.sweep", "base": {"scenario": {"duration": 6}, "lstm": {"enabled": false}},
                                   "grid": {"scenario.alpha_noise": [0.25, 0.5, 1.0, 2.0]}})");
  const Design d = design_from_json(doc);
  REQUIRE(d.parameters == std::vector<std::string>{"scenario.alpha_noise"});
  REQUIRE(d.points.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto c = phm::sweep::point_config(d, i);
    CHECK(c.simulation.scenario.alpha_noise == std::vector<double>{0.25, 0.5, 1.0, 2.0}[i]);
    CHECK(c.simulation.scenario.duration == 6);
    CHECK_FALSE(c.run_lstm);
    CHECK(c.threads == 1);  // points run in parallel, each on one thread
    // everything else is the reference configuration
    CHECK(c.simulation.drivetrain.stiffness == phm::pipeline::paper_config().simulation.drivetrain.stiffness);
  }
  CHECK(phm::sweep::format_value(d.points[2][0]) == "1");
}

TEST_CASE("grids expand with the last path fastest, blocks combine as a product", "[sweep]") {
  const auto doc = json::parse(R"({"format": "phm.sweep", "version": 1,
      "grid": {"drivetrain.stiffness": [25, 50], "scenario.alpha_noise": [1, 2, 3]},
      "points": [{"features.window": 50}, {"features.window": 100}]})");
  const Design d = design_from_json(doc);
  REQUIRE(d.parameters == std::vector<std::string>{"drivetrain.stiffness", "scenario.alpha_noise", "features.window"});
  REQUIRE(d.points.size() == 12);
  CHECK(d.points[0] == std::vector<json>{25, 1, 50});
  CHECK(d.points[1] == std::vector<json>{25, 1, 100});
  CHECK(d.points[2] == std::vector<json>{25, 2, 50});
  CHECK(d.points[11] == std::vector<json>{50, 3, 100});
  CHECK(phm::sweep::point_config(d, 11).features.windows.length == 100);
  // the echo (design.json) reads back to the same points and base
  const Design again = design_from_json(phm::sweep::design_to_json(d));
  CHECK(again.points.size() == d.points.size());
  for (std::size_t i = 0; i < d.points.size(); ++i)
    CHECK(phm::sweep::point_document(again, i) == phm::sweep::point_document(d, i));
  CHECK(phm::sweep::design_to_json(again) == phm::sweep::design_to_json(d));
}

TEST_CASE("dotted paths reach object keys and array elements, and name what is missing", "[sweep]") {
  json doc = phm::pipeline::config_to_json(phm::pipeline::paper_config());
  CHECK(phm::sweep::at_dotted_path(doc, "drivetrain.stiffness", "grid") == 50.0);
  CHECK(phm::sweep::at_dotted_path(doc, "modes.9.name", "grid") == "M9");
  CHECK_THROWS_WITH(phm::sweep::at_dotted_path(doc, "modes.10.name", "grid"),
                    Catch::Contains("grid.modes.10.name: no such key") && Catch::Contains("array of 10 elements"));
  CHECK_THROWS_WITH(phm::sweep::at_dotted_path(doc, "scenario.alpha_nois", "grid"),
                    Catch::Contains("'alpha_nois' is not in scenario") && Catch::Contains("alpha_noise"));
  CHECK_THROWS_WITH(phm::sweep::at_dotted_path(doc, "scenario.duration.x", "grid"), Catch::Contains("a value"));
  // an array element of a point takes effect
  const Design d = design_from_json(json::parse(R"({"format": "phm.sweep", "grid": {"modes.9.bearing_tau": [0.07]}})"));
  CHECK(phm::sweep::point_config(d, 0).simulation.modes[9].bearing_tau == 0.07);
}

TEST_CASE("bad designs are refused naming the key", "[sweep]") {
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "grid": {"drivetrain.stifness": [1]}})")),
             Catch::Contains("grid.drivetrain.stifness: no such key"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "grid": {"scenario.seed": []}})")),
             Catch::Contains("grid.scenario.seed: must be a non-empty list"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "points": [{"scenario.seed": 1}, {"scenario.duration": 3}]})")),
             Catch::Contains("points[1].scenario.duration: is not set by points[0]"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "grid": {"scenario.seed": [1]}, "points": [{"scenario.seed": 2}]})")),
             Catch::Contains("scenario.seed: is varied by two blocks"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "random": {"count": 3, "ranges": {"scenario.alpha_noise": [2, 1]}}})")),
             Catch::Contains("random.ranges.scenario.alpha_noise: needs finite lo < hi"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "latin_hypercube": {"count": 0, "ranges": {"scenario.alpha_noise": [1, 2]}}})")),
             Catch::Contains("latin_hypercube.count: must be >= 1"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "base": {"drivetrain": {"stiffness": -1}}})")),
             Catch::Contains("base: drivetrain.stiffness"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.sweep", "gird": {}})")), Catch::Contains("gird"));
  CHECK_THAT(error_of(json::parse(R"({"format": "phm.pipeline"})")), Catch::Contains("phm.sweep"));
  // 10^7 points: refused before anything is allocated
  json big = {{"format", "phm.sweep"}, {"grid", json::object()}};
  std::vector<int> ten(10, 1);
  for (const char* p : {"scenario.seed", "scenario.duration", "scenario.alpha_noise", "scenario.transient",
                        "drivetrain.stiffness", "drivetrain.damping", "features.window"})
    big["grid"][p] = ten;
  CHECK_THAT(error_of(big), Catch::Contains("more than 1000000 points"));
}

TEST_CASE("Latin hypercube puts one point in every stratum of every range, seeds reproduce", "[sweep]") {
  const auto make = [](std::uint64_t seed, const char* kind) {
    json doc = {{"format", "phm.sweep"},
                {kind, {{"count", 20}, {"seed", seed},
                        {"ranges", {{"drivetrain.stiffness", {20.0, 120.0}}, {"scenario.alpha_noise", {0.5, 4.5}}}}}}};
    return design_from_json(doc);
  };
  const Design d = make(7, "latin_hypercube");
  REQUIRE(d.points.size() == 20);
  const std::pair<double, double> bounds[] = {{20.0, 120.0}, {0.5, 4.5}};
  for (std::size_t k = 0; k < 2; ++k) {
    const auto [lo, hi] = bounds[k];
    std::set<long> strata;
    for (const auto& p : d.points) {
      const double x = p[k].get<double>();
      REQUIRE(x >= lo);
      REQUIRE(x < hi);
      strata.insert(static_cast<long>(std::floor((x - lo) / (hi - lo) * 20)));
    }
    CHECK(strata.size() == 20);  // every one of the 20 strata holds exactly one point
  }
  CHECK(make(7, "latin_hypercube").points == d.points);
  CHECK(make(8, "latin_hypercube").points != d.points);
  // plain random draws stay in range and differ from the hypercube
  const Design r = make(7, "random");
  for (const auto& p : r.points) {
    CHECK(p[0].get<double>() >= 20.0);
    CHECK(p[0].get<double>() < 120.0);
  }
  CHECK(r.points != d.points);
}
