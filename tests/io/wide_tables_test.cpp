// Tables with very many columns (the fuzz_npy campaign's timeout: a 128-byte `.npy` of shape
// (0, 74745), whose columns were checked for duplicate names pair by pair, 2.8e9 comparisons). Name
// lookups and duplicate checks are now linear or log-linear in the number of columns; at 300,000
// columns (a CSV header; a 2-D .npy is limited to 100,000) the pairwise versions would need 4.5e10
// comparisons (minutes, past ctest's timeout).
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace io = phm::io;

namespace {

// A (0, cols) float64 array in NumPy's format, header padded to a multiple of 64 bytes.
std::string empty_npy(std::size_t cols) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (0, " + std::to_string(cols) + "), }";
  const std::size_t total = (10 + dict.size() + 1 + 63) / 64 * 64;
  dict.append(total - 10 - dict.size() - 1, ' ').push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(dict.size() & 0xff));
  out.push_back(static_cast<char>(dict.size() >> 8));
  return out + dict;
}

}  // namespace

TEST_CASE("a (0, N) .npy with 100,000 columns (the limit) becomes a table, named and indexed", "[io][npy][wide]") {
  const io::NpyArray a = io::parse_npy(empty_npy(100000), "wide.npy");
  const io::Table t = io::table_from_npy(a, "x", "wide.npy");
  REQUIRE(t.cols() == 100000);
  CHECK(t.rows() == 0);
  CHECK(t.index("x:1") == 0);
  CHECK(t.index("x:100000") == 99999);
  CHECK(t.has("x:50000"));
  CHECK_FALSE(t.has("x:100001"));
}

// fuzz_npy, session 6: a 128-byte (0, 1,900,000) array passed the memory check (~0.5 GB) and took
// 76 s under the sanitizers to become a table; the column count is now bounded on its own.
TEST_CASE("a 2-D .npy of more than 100,000 columns is refused with the count", "[io][npy][wide]") {
  const io::NpyArray a = io::parse_npy(empty_npy(1900000), "wide.npy");
  REQUIRE_THROWS_WITH(io::table_from_npy(a, "x", "wide.npy"),
                      Catch::Contains("wide.npy: a 2-D array of 1900000 columns: phm reads at most 100000") &&
                          Catch::Contains("save the transpose"));
}

TEST_CASE("a (0, N) .npy declaring more columns than memory holds is refused before any is made", "[io][npy][wide]") {
  const io::NpyArray a = io::parse_npy(empty_npy(1'000'000'000'000ULL), "huge.npy");
  REQUIRE_THROWS_WITH(io::table_from_npy(a, "x", "huge.npy"),
                      Catch::Contains("huge.npy: a table of 1000000000000 columns would need") &&
                          Catch::Contains("read fewer columns"));
}

TEST_CASE("a CSV header of 300,000 names is checked for duplicates in one pass", "[io][csv][wide]") {
  std::string text, row;
  for (int j = 1; j <= 300000; ++j) {
    if (j > 1) {
      text.push_back(',');
      row.push_back(',');
    }
    text.push_back('c');
    text.append(std::to_string(j));
    row.push_back('0');
  }
  const std::string csv = text + "\n" + row + "\n";
  const io::Table t = io::parse_csv(csv, "wide.csv");
  CHECK(t.cols() == 300000);
  CHECK(t.index("c300000") == 299999);
  // the last name repeated: the message names it, as before
  const std::string dup = text + ",c7\n" + row + ",0\n";
  REQUIRE_THROWS_WITH(io::parse_csv(dup, "dup.csv"), Catch::Contains("dup.csv: duplicate column name 'c7'"));
}

// The streamed reader (phm gmm score/features on a .npy) gathers plain 2-D float64 columns itself;
// it applies the same limit, at the first chunk.
TEST_CASE("a streamed (1, N) .npy of more than 100,000 columns is refused with the count", "[io][npy][wide]") {
  std::string npy = empty_npy(150000);
  const auto at = npy.find("(0, 150000)");
  REQUIRE(at != std::string::npos);
  npy.replace(at, 11, "(1, 150000)");  // same length: the header stays padded
  npy.append(150000 * 8, '\0');
  const auto path = std::filesystem::temp_directory_path() / "phm_wide_streamed_test.npy";
  std::ofstream(path, std::ios::binary) << npy;
  io::Table chunk;
  const auto read_all = [&] {
    io::ChunkReader r(path, {}, 16);
    while (r.next(chunk)) {
    }
  };
  REQUIRE_THROWS_WITH(read_all(), Catch::Contains("a 2-D array of 150000 columns: phm reads at most 100000"));
  std::filesystem::remove(path);
}
