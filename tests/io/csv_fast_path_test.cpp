// The CSV readers' fast paths (src/io/decimal.hpp: fast_float in place; io::parse_csv's numeric
// rows) must read every number to the bits of an independent correctly rounded reader (glibc's
// strtod) and of the general path (parse_number), and hand every other row to the general path
// with the right line numbers.
#include <phm/io.hpp>
#include <phm/io/delimited.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using phm::io::NumberStatus;

namespace {

// Numbers in the spellings CSV files hold: shortest round trip, 17 significant digits, short
// exponents, fixed with many decimals, leading zeros, a lone '.', capital E, subnormals, the
// extremes and values that underflow to zero.
std::vector<std::string> spellings(std::size_t count) {
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal;
  std::vector<std::string> out = {"0",       "-0",       "0.0",      ".5",        "-.5",       "5.",
                                  "000123.5", "1E5",      "-2.5e-3",  "1e-310",    "4.9e-324",  "2e-324",
                                  "-1e-400",  "2.2250738585072014e-308", "1.7976931348623157e308",
                                  "9007199254740993", "0.30000000000000004", "123456789012345678901234567890"};
  char buffer[400];
  while (out.size() < count) {
    const std::uint64_t bits = rng();
    double v = std::bit_cast<double>(bits);
    if (!std::isfinite(v)) continue;
    switch (out.size() % 5) {
      case 0: {  // any finite double, shortest round trip
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
        out.emplace_back(buffer, r.ptr);
        break;
      }
      case 1:
        std::snprintf(buffer, sizeof buffer, "%.17g", normal(rng) * 1e3);
        out.emplace_back(buffer);
        break;
      case 2:
        std::snprintf(buffer, sizeof buffer, "%.3e", normal(rng));
        out.emplace_back(buffer);
        break;
      case 3:
        std::snprintf(buffer, sizeof buffer, "%.25f", normal(rng));
        out.emplace_back(buffer);
        break;
      default: {  // a shortest-round-trip standard normal, as numpy.savetxt('%r') writes them
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, normal(rng));
        out.emplace_back(buffer, r.ptr);
      }
    }
  }
  return out;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("CSV fast paths read every number to the bits of strtod and of the general path", "[io][csv]") {
  const std::vector<std::string> cells = spellings(20000);
  constexpr std::size_t columns = 4;
  std::string csv = "a,b,c,d\n", quoted = csv;
  for (std::size_t i = 0; i < cells.size(); i += columns) {
    for (std::size_t j = 0; j < columns; ++j) {
      csv += cells[i + j] + (j + 1 < columns ? "," : "\n");
      // The same cell quoted on every seventh row: that row goes through the general path.
      quoted += ((i / columns) % 7 == 3 && j == 2 ? "\"" + cells[i + j] + "\"" : cells[i + j]) +
                (j + 1 < columns ? "," : "\r\n");
    }
  }
  const phm::io::Table fast = phm::io::parse_csv(csv);
  const phm::io::Table mixed = phm::io::parse_csv(quoted);
  const phm::io::NumericTable numbers = phm::io::parse_delimited(csv);
  REQUIRE(fast.rows() == cells.size() / columns);
  REQUIRE(mixed.rows() == fast.rows());
  REQUIRE(numbers.values.rows() == static_cast<phm::Index>(fast.rows()));
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t row = i / columns, column = i % columns;
    // glibc's strtod is correctly rounded, subnormals and underflow to +-0 included, as phm is.
    const double expected = std::strtod(cells[i].c_str(), nullptr);
    double general = -1;
    REQUIRE(phm::io::parse_number(cells[i], general) == NumberStatus::ok);
    const bool ok = same_bits(fast.values(column)[row], expected) && same_bits(mixed.values(column)[row], expected) &&
                    same_bits(numbers.values(static_cast<phm::Index>(row), static_cast<phm::Index>(column)), expected) &&
                    same_bits(general, expected);
    if (!ok && ++mismatches <= 5) {
      INFO("cell '" << cells[i] << "'");
      CHECK(same_bits(fast.values(column)[row], expected));
      CHECK(same_bits(mixed.values(column)[row], expected));
      CHECK(same_bits(general, expected));
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("CSV fast path: underflow reads as a signed zero, overflow is reported with its line and column",
          "[io][csv]") {
  const phm::io::Table t = phm::io::parse_csv("x,y\n2e-324,-1e-400\n1,2\n");
  CHECK(same_bits(t.values(0)[0], 0.0));
  CHECK(same_bits(t.values(1)[0], -0.0));
  REQUIRE_THROWS_WITH(phm::io::parse_csv("x,y\n1,2\n3,1.8e308\n", "o.csv"),
                      Catch::Contains("o.csv: line 3, column 'y': '1.8e308' is outside the range of a double"));
  REQUIRE_THROWS_WITH(phm::io::parse_delimited("1,2\n3,-1.8e308\n", {}, "o.csv"),
                      Catch::Contains("o.csv: line 2, column 2: '-1.8e308' is outside the range of a double"));
}

TEST_CASE("CSV fast path: rows it declines are read by the general path, with the file's line numbers",
          "[io][csv]") {
  std::string csv = "id,x\n";
  for (int i = 0; i < 1000; ++i) csv += "007," + std::to_string(i) + ".5\r\n";
  csv += "\n";          // a blank line (line 1002), skipped
  csv += " 8,+1.5\n";   // blanks and a '+' sign (line 1003): the general path accepts both
  csv += "009,2.5\n";
  const phm::io::Table t = phm::io::parse_csv(csv);
  REQUIRE(t.rows() == 1002);
  CHECK(t.values(0)[1000] == 8.0);
  CHECK(t.values(1)[1000] == 1.5);
  CHECK(t.text("id")[1001] == "009");  // numeric column, spelling kept
  CHECK(t.text("id")[0] == "007");
  // A text cell after a thousand fast rows demotes the column; every earlier cell keeps its text.
  const phm::io::Table demoted = phm::io::parse_csv(csv + "abc,3\n");
  REQUIRE_FALSE(demoted.is_numeric(0));
  CHECK(demoted.text("id")[0] == "007");
  CHECK(demoted.text("id")[1002] == "abc");
  CHECK(demoted.values(1)[1002] == 3.0);
  // Line numbers in messages count the lines the fast path read.
  REQUIRE_THROWS_WITH(phm::io::parse_csv(csv + "1,2,3\n", "l.csv"),
                      Catch::Contains("l.csv: line 1005 has 3 fields but the header has 2"));
  REQUIRE_THROWS_WITH(phm::io::parse_csv("a,b\n1,2\n3\n", "s.csv"),
                      Catch::Contains("s.csv: line 3 has 1 fields but the header has 2"));
  // No final newline, and a final "\r" without one.
  CHECK(phm::io::parse_csv("a,b\n1,2").values(1)[0] == 2.0);
  CHECK(phm::io::parse_csv("a,b\n1,2\r").values(1)[0] == 2.0);
}
