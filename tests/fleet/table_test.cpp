// phm::fleet long tables: grouping, order checks and messages naming the row and unit.
#include <phm/fleet.hpp>
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;
using phm::fleet::TableOptions;

namespace {
const fs::path table_file = fs::path(PHM_TEST_DATA_DIR) / "fleet" / "fleet_table.csv";
const TableOptions cycles{.unit_column = "unit", .time_column = "cycle"};
}  // namespace

TEST_CASE("long table: units in order of appearance, every numeric column a feature", "[fleet][unit]") {
  const auto fleet = phm::fleet::read_unit_table(table_file, cycles);
  REQUIRE(fleet.units.size() == 4);
  CHECK(fleet.feature_names == std::vector<std::string>{"wear", "temperature", "noise"});
  const int lives[] = {40, 55, 70, 48};
  for (std::size_t u = 0; u < 4; ++u) {
    const std::string expected[] = {"u1", "u2", "u3", "u4"};
    CHECK(fleet.units[u].name == expected[u]);
    REQUIRE(fleet.units[u].time.size() == lives[u]);
    CHECK(fleet.units[u].time(lives[u] - 1) == lives[u]);
  }
  const auto table = phm::io::read_csv(table_file);
  CHECK(fleet.units[1].features(0, 1) == table.column("temperature")(40));  // u2 starts at data row 41

  const auto chosen = phm::fleet::read_unit_table(table_file, {.unit_column = "unit", .time_column = "cycle",
                                                               .columns = {"temperature", "wear"}});
  CHECK(chosen.feature_names == std::vector<std::string>{"temperature", "wear"});
  CHECK(chosen.units[2].features.col(1) == fleet.units[2].features.col(0));

  // to_table is the inverse: interleaved rows group back to the same units
  const auto back = phm::fleet::split_units(phm::fleet::to_table(fleet, "unit", "cycle"), cycles);
  for (std::size_t u = 0; u < 4; ++u) CHECK(back.units[u].features == fleet.units[u].features);
}

TEST_CASE("long table: interleaved units, bad rows named by line and unit", "[fleet][unit]") {
  using phm::fleet::split_units;
  const auto t = phm::io::parse_csv("unit,cycle,a\nA,1,0.5\nB,1,0.1\nA,2,0.6\nB,2,0.2\n", "t.csv");
  const auto fleet = split_units(t, cycles, "t.csv");
  REQUIRE(fleet.units.size() == 2);
  CHECK(fleet.units[0].features(1, 0) == 0.6);

  CHECK_THROWS_WITH(split_units(phm::io::parse_csv("unit,cycle,a\nA,1,0.5\nB,1,0.1\nA,1,0.6\nB,2,0.2\n"), cycles, "t.csv"),
                    Catch::Contains("t.csv line 4: unit 'A': time 1 does not increase"));
  CHECK_THROWS_WITH(split_units(phm::io::parse_csv("unit,cycle,a\nA,1,0.5\nA,2,nan\n"), cycles, "t.csv"),
                    Catch::Contains("t.csv line 3: unit 'A': column 'a' is not finite"));
  CHECK_THROWS_WITH(split_units(phm::io::parse_csv("unit,cycle,a\nA,1,0.5\nA,2,0.7\nB,1,0.1\n"), cycles, "t.csv"),
                    Catch::Contains("t.csv line 4: unit 'B' has a single row"));
  CHECK_THROWS_WITH(split_units(t, {.unit_column = "machine", .time_column = "cycle"}, "t.csv"),
                    Catch::Contains("no unit column 'machine'"));
  CHECK_THROWS_WITH(split_units(t, {.unit_column = "unit", .time_column = "cycle", .columns = {"b"}}, "t.csv"),
                    Catch::Contains("no column named 'b'"));
  CHECK_THROWS_WITH(split_units(phm::io::parse_csv("unit,cycle\nA,1\nA,2\n"), cycles, "t.csv"),
                    Catch::Contains("no numeric feature column"));
  CHECK_NOTHROW(fleet.validate());
}
