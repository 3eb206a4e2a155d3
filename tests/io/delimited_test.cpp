#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using phm::io::DelimitedOptions;
using phm::io::parse_delimited;

namespace {
std::string error_of(std::string_view text, const DelimitedOptions& o = {}) {
  try {
    (void)parse_delimited(text, o, "src.csv");
  } catch (const phm::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("parse_delimited: FEMTO rows, headerless, comma detected", "[io][delimited]") {
  const auto t = parse_delimited("9,39,39,65664,0.552,-0.146\n9,39,39,65703,0.501,-0.48\n");
  REQUIRE_FALSE(t.had_header);
  REQUIRE(t.delimiter == ',');
  REQUIRE(t.names == std::vector<std::string>{"1", "2", "3", "4", "5", "6"});
  REQUIRE(t.values.rows() == 2);
  REQUIRE(t.values.cols() == 6);
  CHECK(t.values(0, 3) == 65664.0);
  CHECK(t.values(0, 4) == 0.552);
  CHECK(t.values(1, 5) == -0.48);
}

TEST_CASE("parse_delimited: ';' and tab and blank separated, header detected", "[io][delimited]") {
  const auto s = parse_delimited("9;21;47;9;119.34\r\n9;21;48;0;119.35\r\n");
  REQUIRE(s.delimiter == ';');
  CHECK(s.values(1, 4) == 119.35);
  const auto tab = parse_delimited("a\tb\n1\t2\n3\t4\n");
  REQUIRE(tab.delimiter == '\t');
  REQUIRE(tab.had_header);
  REQUIRE(tab.names == std::vector<std::string>{"a", "b"});
  CHECK(tab.values(1, 0) == 3.0);
  const auto blank = parse_delimited("  1   2.5 -3\n4 5 6  \n");
  REQUIRE(blank.delimiter == ' ');
  REQUIRE(blank.values.cols() == 3);
  CHECK(blank.values(0, 2) == -3.0);
  CHECK(blank.values(1, 2) == 6.0);
  const auto one = parse_delimited("x\n1\n2\n");
  REQUIRE(one.names == std::vector<std::string>{"x"});
  REQUIRE(one.values.rows() == 2);
}

TEST_CASE("parse_delimited: comments, blank lines, BOM, quoted header, explicit options", "[io][delimited]") {
  DelimitedOptions o;
  o.comment = '#';
  const auto t = parse_delimited("\xEF\xBB\xBF# recorded 2024\n\"t\",\"x, y\"\n\n0,1\n# gap\n1,2\n", o);
  REQUIRE(t.names == std::vector<std::string>{"t", "x, y"});
  REQUIRE(t.values.rows() == 2);
  CHECK(t.values(1, 1) == 2.0);
  DelimitedOptions absent;
  absent.header = DelimitedOptions::Header::absent;
  REQUIRE_THROWS_WITH(parse_delimited("a,b\n1,2\n", absent, "f"), Catch::Contains("line 1, column 1") &&
                                                                       Catch::Contains("'a' is not a number"));
  DelimitedOptions present;
  present.header = DelimitedOptions::Header::present;
  const auto numeric_header = parse_delimited("10,20\n1,2\n", present);
  REQUIRE(numeric_header.names == std::vector<std::string>{"10", "20"});
  REQUIRE(numeric_header.values.rows() == 1);
  DelimitedOptions semi;
  semi.delimiter = ';';
  REQUIRE(parse_delimited("1;2\n", semi).values.cols() == 2);
}

TEST_CASE("parse_delimited: ragged rows and bad cells name source, line and column", "[io][delimited]") {
  CHECK_THAT(error_of("1,2,3\n4,5\n"), Catch::Contains("src.csv: line 2 has 2 fields but 3"));
  CHECK_THAT(error_of("1,2\n4,5,6\n"), Catch::Contains("line 2 has 3 fields but 2"));
  CHECK_THAT(error_of("# c\n1,2\n\n4,x\n", [] { DelimitedOptions o; o.comment = '#'; return o; }()),
             Catch::Contains("line 4, column 2: 'x' is not a number"));
  CHECK_THAT(error_of("1,2\n3,\n"), Catch::Contains("line 2, column 2: empty cell"));
  CHECK_THAT(error_of("1 2\n3 4 5\n"), Catch::Contains("line 2 has 3 fields but 2"));
  CHECK_THAT(error_of("a,a\n1,2\n"), Catch::Contains("duplicate column name 'a'"));
  CHECK_THAT(error_of(""), Catch::Contains("empty input"));
  CHECK_THAT(error_of("\n  \n"), Catch::Contains("empty input"));
}

TEST_CASE("parse_number: the documented grammar", "[io][delimited]") {
  using phm::io::NumberStatus;
  double v = 0;
  for (const char* good : {"1", "-1.5", "+1.5", " 2 ", ".5", "5.", "1e3", "1E-3", "-0", "nan", "NaN", "inf", "-Infinity"})
    CHECK(phm::io::parse_number(good, v) == NumberStatus::ok);
  for (const char* bad : {"+-1.5", "-+1", "--1", "++1", "", " ", "1e", "0x10", "1,5", "nan(1)", "infin", "1 2", "e5", "."})
    CHECK(phm::io::parse_number(bad, v) == NumberStatus::not_a_number);
  REQUIRE(phm::io::parse_number("+1.5", v) == NumberStatus::ok);
  CHECK(v == 1.5);
  // Underflow rounds to a signed zero, values within the subnormal range are kept.
  REQUIRE(phm::io::parse_number("2e-324", v) == NumberStatus::ok);
  CHECK(v == 0.0);
  REQUIRE(phm::io::parse_number("-2e-324", v) == NumberStatus::ok);
  CHECK((v == 0.0 && std::signbit(v)));
  REQUIRE(phm::io::parse_number("5e-324", v) == NumberStatus::ok);
  CHECK(v == DBL_TRUE_MIN);
  CHECK(phm::io::parse_number("1.8e308", v) == NumberStatus::overflow);
  CHECK(phm::io::parse_number("-1e400", v) == NumberStatus::overflow);
  REQUIRE(phm::io::parse_number("1.7976931348623157e308", v) == NumberStatus::ok);
  CHECK(v == DBL_MAX);
  CHECK_THAT(error_of("x\n1\n1.8e308\n"), Catch::Contains("line 3, column 1: '1.8e308' is outside the range"));
  CHECK_THAT(error_of("x\n+-1.5\n"), Catch::Contains("line 2, column 1: '+-1.5' is not a number"));
}

TEST_CASE("parse_delimited: invalid UTF-8 header reported with its byte offset", "[io][delimited]") {
  CHECK_THAT(error_of("t,caf\xE9\n0,1\n"), Catch::Contains("not valid UTF-8: byte 0xE9 at byte offset 5"));
  const auto ok = parse_delimited("t,caf\xC3\xA9\n0,1\n");
  CHECK(ok.names[1] == "caf\xC3\xA9");
  using phm::io::detail::invalid_utf8_offset;
  CHECK(invalid_utf8_offset("\xED\xA0\x80") == 0);   // surrogate
  CHECK(invalid_utf8_offset("a\xC0\xAF") == 1);      // overlong
  CHECK(invalid_utf8_offset("ab\xF0\x9F\x98") == 2); // truncated
  CHECK(invalid_utf8_offset("\xF0\x9F\x98\x80") == std::string_view::npos);
}

TEST_CASE("parse_delimited: BOM is exactly EF BB BF", "[io][delimited]") {
  // U+FF54 (fullwidth t) starts with EF as well and must be kept.
  const auto t = parse_delimited("\xEF\xBD\x94,alpha\n0,1\n");
  CHECK(t.names[0] == "\xEF\xBD\x94");
}

TEST_CASE("read_delimited: a folder is refused with the OS reason", "[io][delimited]") {
  const fs::path dir = fs::temp_directory_path() / "phm_delimited_dir_test";
  fs::create_directories(dir);
  REQUIRE_THROWS_WITH(phm::io::read_delimited(dir), Catch::Contains("Is a directory") && Catch::Contains("folder"));
  REQUIRE_THROWS_WITH(phm::io::read_delimited(dir / "missing.csv"), Catch::Contains("No such file or directory"));
  fs::remove_all(dir);
}

TEST_CASE("parse_csv: labels keep their text, BOM exact, grammar, overflow with row and cell", "[io][csv]") {
  std::string csv = "x,label\n";
  for (int i = 0; i < 200; ++i) csv += "1,007\n";
  csv += "2,7\n";
  const auto t = phm::io::parse_csv(csv, "l.csv");
  REQUIRE(t.is_numeric(1));
  const auto labels = t.text("label");
  REQUIRE(labels.size() == 201);
  CHECK(labels.front() == "007");
  CHECK(labels.back() == "7");
  // A column that turns to text later keeps the spelling of its earlier cells.
  const auto demoted = phm::io::parse_csv("x,label\n1,007\n2,1e0\n3,\"a,b\"\n4,M0\n", "d.csv");
  REQUIRE_FALSE(demoted.is_numeric(1));
  CHECK(demoted.text("label") == std::vector<std::string>{"007", "1e0", "a,b", "M0"});
  REQUIRE_THROWS_WITH(demoted.column("label"), Catch::Contains("line 4: 'a,b'"));
  // BOM: exactly EF BB BF.
  CHECK(phm::io::parse_csv("\xEF\xBB\xBFt,a\n0,1\n").names()[0] == "t");
  CHECK(phm::io::parse_csv("\xEF\xBD\x94,alpha\n0,1\n").names()[0] == "\xEF\xBD\x94");
  // Grammar: one sign only.
  const auto signs = phm::io::parse_csv("x\n+-1.5\n2\n");
  CHECK_FALSE(signs.is_numeric(0));
  CHECK(phm::io::parse_csv("x\n+1.5\n 2 \n").column("x")[0] == 1.5);
  REQUIRE_THROWS_WITH(phm::io::parse_csv("x\n1\n1.8e308\n", "o.csv"),
                      Catch::Contains("o.csv: line 3, column 'x': '1.8e308' is outside the range"));
  CHECK(phm::io::parse_csv("x\n1\n2e-324\n").column("x")[1] == 0.0);
  // A text column may hold anything, including what would overflow as a number.
  CHECK(phm::io::parse_csv("x\n1e999\nM0\n").text("x") == std::vector<std::string>{"1e999", "M0"});
  // Latin-1 header: refused at parse time with the byte and its offset.
  REQUIRE_THROWS_WITH(phm::io::parse_csv("t,caf\xE9\n0,1\n", "h.csv"),
                      Catch::Contains("h.csv: the header row is not valid UTF-8 (byte 233 at byte offset 5"));
}

TEST_CASE("parse_csv: RFC 4180 quoted fields with newlines, doubled quotes and CRLF line ends", "[io][csv]") {
  // docs/file_formats.md: fields with ',', '"' or newlines are quoted, '"' doubled; CRLF accepted.
  const auto t = phm::io::parse_csv("x,note\r\n1,\"two\nlines\"\r\n2,\"say \"\"hi\"\"\"\r\n3,\"a,\r\nb\"\r\n", "q.csv");
  REQUIRE(t.rows() == 3);
  CHECK(t.column("x")[2] == 3.0);
  const auto notes = t.text("note");
  REQUIRE(notes.size() == 3);
  CHECK(notes[0] == "two\nlines");
  CHECK(notes[1] == "say \"hi\"");
  CHECK(notes[2] == "a,\r\nb");  // inside quotes the line end is data, kept as written
}
