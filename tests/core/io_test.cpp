#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;

TEST_CASE("parse_csv: numeric and text columns, quoting, CRLF and blank lines", "[io][unit]") {
  const auto t = phm::io::parse_csv("t,alpha,mode\r\n0,1.5,M0\r\n0.001,-2e-3,\"M,1\"\r\n\r\n", "test");
  REQUIRE(t.rows() == 2);
  REQUIRE(t.cols() == 3);
  REQUIRE(t.is_numeric(0));
  REQUIRE(t.is_numeric(1));
  REQUIRE_FALSE(t.is_numeric(2));
  REQUIRE(t.column("alpha")[1] == -2e-3);
  REQUIRE(t.text("mode")[1] == "M,1");
  REQUIRE(t.matrix({"alpha", "t"})(0, 0) == 1.5);
  REQUIRE(t.numeric_names({"t"}) == std::vector<std::string>{"alpha"});
}

TEST_CASE("format_csv/parse_csv round trip is exact for doubles", "[io][unit]") {
  phm::io::Table t;
  phm::Vector v(5);
  v << 0.1, 1.0 / 3.0, -1e-300, 12345678.901234567, std::numeric_limits<double>::denorm_min();
  t.add_column("x", v);
  t.add_column("label", std::vector<std::string>{"a", "b\"q", "c", "d", "e"});
  const auto back = phm::io::parse_csv(phm::io::format_csv(t));
  for (int i = 0; i < 5; ++i) REQUIRE(back.column("x")[i] == v[i]);
  REQUIRE(back.text("label")[1] == "b\"q");
}

TEST_CASE("parse_csv rejects malformed input with the line number", "[io][unit]") {
  REQUIRE_THROWS_WITH(phm::io::parse_csv("", "f.csv"), Catch::Contains("f.csv: empty CSV"));
  REQUIRE_THROWS_WITH(phm::io::parse_csv("a,b\n1,2\n3\n", "f.csv"), Catch::Contains("line 3 has 1 fields"));
  REQUIRE_THROWS_WITH(phm::io::parse_csv("a,a\n1,2\n", "f.csv"), Catch::Contains("duplicate column name 'a'"));
  REQUIRE_THROWS_WITH(phm::io::parse_csv("a,\n1,2\n", "f.csv"), Catch::Contains("header column 2 has no name"));
  const auto t = phm::io::parse_csv("a\n1\n");
  REQUIRE_THROWS_WITH(t.column("b"), Catch::Contains("no column named 'b' (columns: a)"));
}

TEST_CASE("write_file_atomic leaves no partial file and keeps the old one on failure", "[io][unit]") {
  const fs::path dir = fs::temp_directory_path() / "phm_io_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.csv";
  phm::io::write_file_atomic(target, "first\n");
  REQUIRE(phm::io::read_file(target) == "first\n");
  auto no_temporaries = [&] {
    for (const auto& entry : fs::directory_iterator(dir))
      CHECK(entry.path().filename().string().find(".phm-tmp-") == std::string::npos);
  };
  // The old file is at risk: a command writes the existing target first, then a second output
  // that fails (its folder is missing). The whole set is refused and `target` keeps its bytes.
  {
    phm::io::OutputSet outputs;
    phm::io::OutputSet::Scope scope(outputs);
    phm::io::write_file_atomic(target, "second\n");
    REQUIRE_THROWS(phm::io::write_file_atomic(dir / "missing_dir" / "x.csv", "x"));
  }
  CHECK(phm::io::read_file(target) == "first\n");
  CHECK_FALSE(fs::exists(dir / "missing_dir"));
  no_temporaries();
  // A failing commit (the second target's folder, with its staged temporary, removed after
  // staging: its rename fails) changes nothing either.
  {
    phm::io::OutputSet outputs;
    outputs.add(target, "third\n");
    fs::create_directories(dir / "sub");
    outputs.add(dir / "sub" / "later.csv", "y");
    fs::remove_all(dir / "sub");
    REQUIRE_THROWS(outputs.commit());
  }
  CHECK(phm::io::read_file(target) == "first\n");
  no_temporaries();
  // And a successful set replaces it.
  phm::io::write_file_atomic(target, "fourth\n");
  CHECK(phm::io::read_file(target) == "fourth\n");
  no_temporaries();
  fs::remove_all(dir);
}

TEST_CASE("JSON helpers check format and version", "[io][unit]") {
  nlohmann::json doc = {{"format", "phm.test"}, {"version", 1}};
  REQUIRE(phm::io::check_format(doc, "phm.test", 1, "w") == 1);
  REQUIRE_THROWS_WITH(phm::io::check_format(doc, "phm.other", 1, "w"), Catch::Contains("'phm.other' was expected"));
  doc["version"] = 3;
  REQUIRE_THROWS_WITH(phm::io::check_format(doc, "phm.test", 1, "w"), Catch::Contains("unsupported version 3"));
  const fs::path p = fs::temp_directory_path() / "phm_bad.json";
  phm::io::write_file_atomic(p, "{ \"a\": ");
  REQUIRE_THROWS_WITH(phm::io::read_json(p), Catch::Contains("malformed JSON"));
  fs::remove(p);
}
