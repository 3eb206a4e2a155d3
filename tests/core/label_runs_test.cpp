// phm::label_runs: maximal runs of equal labels, occurrences of returning labels.
#include <phm/core/label_runs.hpp>

#include <catch2/catch.hpp>

TEST_CASE("label_runs: maximal runs in order, a returning label counted", "[core][label_runs]") {
  const std::vector<std::string> labels{"M0", "M0", "M1", "M1", "M1", "M0", "M2"};
  const auto runs = phm::label_runs(labels);
  REQUIRE(runs.size() == 4);
  REQUIRE(runs[0].label == "M0");
  REQUIRE(runs[0].begin == 0);
  REQUIRE(runs[0].end == 2);
  REQUIRE(runs[1].label == "M1");
  REQUIRE(runs[1].size() == 3);
  REQUIRE(runs[2].begin == 5);
  REQUIRE(runs[2].occurrence == 2);
  REQUIRE(runs[2].name() == "M0 (2)");
  REQUIRE(runs[3].name() == "M2");
  REQUIRE(runs[3].end == 7);
}

TEST_CASE("label_runs: no labels, no runs; one label, one run", "[core][label_runs]") {
  REQUIRE(phm::label_runs({}).empty());
  const auto one = phm::label_runs({"a", "a", "a"});
  REQUIRE(one.size() == 1);
  REQUIRE(one[0].size() == 3);
  REQUIRE(one[0].name() == "a");
}
