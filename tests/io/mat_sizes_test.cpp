// .mat files on which libmatio 1.5.23 allocated sizes the file cannot hold, past phm's earlier checks
// (docs/fuzzing.md, "Findings"): the v4 byte order libmatio really uses, each variable's declared
// items against its own element and all of them together against memory, and the arrays nested in a
// compressed cell. Fixtures written by tests/data/io/make_mat_sizes.py. Each refusal must come from
// phm's pre-check, from a file and from memory; the valid neighbours must still be read.
#include "mat_test_files.hpp"

#include <cstdlib>
#include <string>
#include <vector>

using phm_mat_test::fixture;
using phm_mat_test::from_memory;
using phm_mat_test::require_refused;

TEST_CASE("a .mat v4 header is read in the byte order libmatio takes from its type", "[io][mat]") {
  // Before: phm read the second header big endian (as its type was found) and passed it; libmatio
  // read it little endian (type 1 names M = 0) and allocated a 150,994,944-byte name.
  require_refused("mat_v4_byte_order.mat",
                  "corrupt .mat (v4) file: the variable at byte 56 declares 16777216 x 16777216 items and a "
                  "150994944-byte name, the file has 17 after it");
  // The CI pass's out-of-memory: a 1,879,048,192-byte name for libmatio, 112 bytes for the old walk.
  require_refused("mat_v4_name_rss.mat",
                  "corrupt .mat (v4) file: the variable at byte 56 declares 16777216 x 16777216 items and a "
                  "1879048192-byte name, the file has 120 after it");
  // A big-endian file (type 1000) is still read.
  for (const auto& table : {phm::io::read_table(fixture("mat_v4_big_endian.mat")), from_memory("mat_v4_big_endian.mat")}) {
    REQUIRE(table.names() == std::vector<std::string>{"x"});
    REQUIRE(table.rows() == 8);
    for (int i = 0; i < 8; ++i) REQUIRE(table.column("x")[i] == static_cast<double>(i + 1));
  }
}

TEST_CASE("a .mat variable may declare no more items than its own element holds", "[io][mat]") {
  // Before: each of the three was compared with the largest element (a 3 kB compressed one, bound
  // 1032 x its size) and read as 100,000 doubles of which one is stored.
  require_refused("mat_many_claims.mat",
                  "corrupt .mat file: variable 'v0' declares 100000 items but its element holds at most 64 bytes");
}

TEST_CASE("the arrays nested in a compressed .mat cell are checked before libmatio lists them", "[io][mat]") {
  // Before: only the outer cell's header was checked; libmatio allocated 400 MB of cell pointers.
  require_refused("mat_nested_cell.mat",
                  "(inside the compressed element at byte 128): corrupt .mat file: the array at byte 56 declares "
                  "50000000 elements in 256 bytes");
  // The unpatched cell beside a numeric variable: the variable is read.
  for (const auto& table : {phm::io::read_table(fixture("mat_cell_beside.mat")), from_memory("mat_cell_beside.mat")}) {
    REQUIRE(table.names() == std::vector<std::string>{"x"});
    REQUIRE(table.rows() == 64);
    REQUIRE(table.column("x")[63] == 63.0);
  }
}

TEST_CASE("the variables of a .mat file are checked against memory together, not one by one", "[io][mat]") {
  // cwru_like.mat: two 64 x 1 doubles and a scalar, 16 bytes per declared item: 1,024 bytes for
  // each channel alone, 2,064 together. Under a 1,500-byte limit each alone fits, the three do not.
  struct Limit {
    const char* before = std::getenv("PHM_MEMORY_LIMIT");
    std::string saved = before ? before : "";
    Limit() { ::setenv("PHM_MEMORY_LIMIT", "1500", 1); }
    ~Limit() { before ? ::setenv("PHM_MEMORY_LIMIT", saved.c_str(), 1) : ::unsetenv("PHM_MEMORY_LIMIT"); }
  } limit;
  REQUIRE_THROWS_WITH(phm::io::read_table(fixture("cwru_like.mat")),
                      Catch::Contains("cwru_like.mat: its 3 variables together would need 2.06 kB"));
  phm::io::ReadOptions one;
  one.variables = {"X097_DE_time"};
  REQUIRE(phm::io::read_table(fixture("cwru_like.mat"), one).rows() == 64);
}

// fuzz_mat, the lead's campaign on the merged tree (seed 21, after 1,475,935 executions): the second
// array of this 608-byte file declares 35 bytes, and its name tag (libmatio reads it at its fixed
// place, bytes 32-39) straddles that end and declares a 4,143,972,359-byte name. Before the check,
// libmatio allocated it while listing (the release tool: 17.5 s, 4.06 GB).
TEST_CASE("a .mat name tag must lie in its array, and so must the name it declares", "[io][mat]") {
  require_refused("mat_name_past_end.mat", "the array at byte 464 of 35 bytes has no room for its name tag at byte 496");
}

// fuzz_mat, the lead's campaign of 2026-12-17 (seed 31, after 2,244,504 executions; the reproducer
// byte for byte): a compressed array whose dimensions tag is 0x08000005 with a count of 0x42000000.
// phm took the upper bits for a small element (no dimensions read), as libmatio does for an
// uncompressed array; for a compressed one libmatio (InflateRankDims) looks at the low 16 bits only
// and callocs the count (4.4 GB for this 712-byte file; ASan's malloc limit stopped the fuzzer).
TEST_CASE("a compressed .mat array's dimensions are read as libmatio inflates them", "[io][mat]") {
  require_refused("mat_compressed_dims.mat", "(inside the compressed element at byte 128): corrupt .mat file: the array "
                                             "at byte 8 declares 1107296256 bytes of dimensions, it has 646");
}

TEST_CASE("a .mat function handle must hold its functions in its own body", "[io][mat]") {
  // Before: libmatio read the handle's one function from the variable after it, failed on the one
  // after that, and leaked the arrays it had read (fuzz_mat, LeakSanitizer: 322 bytes).
  require_refused("mat_function_leak.mat",
                  "corrupt .mat file: the array at byte 192 is a function handle of 1 functions holding 0 arrays "
                  "after its name (libmatio would read the rest from the variables after it)");
  // The shape MATLAB writes: the function inside the handle, a numeric variable after it.
  for (const auto& table :
       {phm::io::read_table(fixture("mat_function_handle.mat")), from_memory("mat_function_handle.mat")}) {
    REQUIRE(table.names() == std::vector<std::string>{"x"});
    REQUIRE(table.rows() == 8);
    REQUIRE(table.column("x")[7] == 8.0);
  }
}
