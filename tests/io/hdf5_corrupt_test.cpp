// A corrupt HDF5 file found by fuzz_hdf5 (tests/data/io/make_corrupt_layout.py: the fuzz seed
// chunked.h5 with one byte of its dataset's layout message changed). libhdf5 1.10.8 fails to open
// the dataset and leaks the decoded message inside H5Dopen (docs/fuzzing.md, "Findings"); phm must
// still refuse the file with one clear message naming it. The leak itself is libhdf5's, suppressed by
// fuzz/lsan.supp in the sanitizer presets.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;
namespace io = phm::io;

TEST_CASE("a dataset with a corrupt layout message is refused with the file and dataset named", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "corrupt_layout.h5";
  io::ReadOptions o;
  REQUIRE_THROWS_AS(io::read_table(file, o), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, o), Catch::Contains("corrupt_layout.h5"));
  o.variables = {"x"};
  REQUIRE_THROWS_WITH(io::read_table(file, o),
                      Catch::Contains("corrupt_layout.h5") && Catch::Contains("cannot open dataset '/x'"));
}

// The shape of the fuzz_hdf5 timeout (fuzz/corpus/hdf5/sparse-declared-timeout): a few kB declaring
// tens of MB in chunks never written, which libhdf5 would fill and phm transpose. Refused before
// the read, naming what is declared and what is stored (make_sparse_chunks.py: 40 MB declared,
// one 800-byte chunk written).
TEST_CASE("a dataset whose declared bytes the file does not store is refused", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "sparse_chunks.h5";
  io::ReadOptions o;
  o.variables = {"x"};
  REQUIRE_THROWS_AS(io::read_table(file, o), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, o),
                      Catch::Contains("sparse_chunks.h5") &&
                          Catch::Contains("dataset '/x' declares 40.0 MB but the file stores 800 bytes") &&
                          Catch::Contains("chunks never written"));
}
