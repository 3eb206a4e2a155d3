// .mat v5 files whose array header libmatio 1.5.23 reads by a fixed layout and trusts (docs/fuzzing.md,
// "Findings"): phm checks that layout, and the inside of compressed variables, before libmatio lists
// the file. Fixtures written by tests/data/io/make_mat_headers.py (mat_dims_type.mat is fuzz_mat's
// reproducer, byte for byte). Each refusal must come from phm's pre-check, from a file and from memory.
#include "mat_test_files.hpp"

#include <filesystem>

using phm_mat_test::fixture;
using phm_mat_test::require_refused;

TEST_CASE("a .mat array whose dimensions are not miINT32 is refused before libmatio takes them for the name",
          "[io][mat]") {
  // Before: libmatio read the dimensions 1 x 0xff000006 as the name's tag and allocated 4,278,190,089 bytes.
  require_refused("mat_dims_type.mat",
                  "corrupt .mat file: the array at byte 656 has dimensions of type 21 and 8 bytes (libmatio reads "
                  "miINT32 dimensions, 4 bytes each)");
}

TEST_CASE("a compressed .mat variable declaring a 4 GB name is refused from its inflated header", "[io][mat]") {
  require_refused("mat_compressed_name.mat",
                  "(inside the compressed element at byte 128): corrupt .mat file: the array at byte 8 declares a "
                  "name of 4294967280 bytes in 528");
}

TEST_CASE("a .mat cell declaring more cells than its bytes can hold is refused before libmatio lists them",
          "[io][mat]") {
  // Before: 400 MB of cell pointers and 50 million cells listed from a 376-byte file.
  require_refused("mat_cell_count.mat", "corrupt .mat file: the array at byte 136 declares 50000000 elements in 240 bytes");
}

TEST_CASE("the .mat header checks accept what scipy.io.savemat writes, compressed or not", "[io][mat]") {
  const auto table = phm::io::read_table(fixture("cwru_like.mat"));
  REQUIRE(table.names().size() == 2);
  for (const char* seed : {"v5.mat", "v5_compressed.mat", "v4.mat"}) {
    INFO(seed);
    const auto path = std::filesystem::path(PHM_TEST_DATA_DIR) / ".." / ".." / "fuzz" / "corpus" / "mat" / seed;
    REQUIRE(phm::io::read_table(path).rows() > 1);
  }
}
