// A corrupt .mat v5 file found by fuzz_mat (docs/fuzzing.md, "Findings"): its third top-level
// element declares 1,207,663,592 bytes in a 720-byte file, and libmatio allocated 3 GB for it
// inside Mat_VarReadNextInfo. phm now checks every element's byte count against the file first.
// The file is the fuzzer's reproducer, kept byte for byte (also in fuzz/corpus/mat/).
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

TEST_CASE("a .mat v5 element whose byte count exceeds the file is refused before libmatio reads it", "[io][mat]") {
  const auto file = std::filesystem::path(PHM_TEST_DATA_DIR) / "io" / "corrupt_element_count.mat";
  REQUIRE_THROWS_AS(phm::io::read_table(file), phm::invalid_argument);
  REQUIRE_THROWS_WITH(phm::io::read_table(file),
                      Catch::Contains("corrupt_element_count.mat: corrupt .mat file: the element at byte 528 declares "
                                      "1207663592 bytes, the file has 184 after it"));
}
