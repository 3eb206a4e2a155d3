// The object headers libhdf5 1.10.8 would decode past their messages (docs/fuzzing.md, "Findings"):
// phm walks every object header before libhdf5 reads it and refuses a message that runs past its
// chunk or declares parts larger than itself, naming the file and the object. Fixtures and their
// origin: tests/data/io/hdf5/make_attribute_h5.py.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace io = phm::io;

namespace {

const fs::path data = fs::path(PHM_TEST_DATA_DIR) / "io" / "hdf5";

std::vector<std::byte> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(raw.size());
  std::memcpy(bytes.data(), raw.data(), raw.size());
  return bytes;
}

io::Recording from_memory(const fs::path& file, const std::string& name) {
  io::ReadOptions o;
  o.format = io::Format::hdf5;
  return io::read_recording(bytes_of(file), o, name);
}

}  // namespace

// The fuzz_hdf5 heap-use-after-free (H5Aexists -> H5O__attr_exists -> H5O__msg_iterate_real): the
// `sample_rate` attribute message of /bearing1/acc is 64 bytes and its dataspace claims 264, so
// libhdf5 copied the value from 192 bytes past the header's chunk. attribute_uaf.h5 is the fuzzer's
// reproducer byte for byte (it is the ASan failure before the fix); attribute_overrun.h5 is the h5py
// seed with only that byte changed (before the fix the dev build read a value from beyond the
// message instead of refusing the file).
TEST_CASE("hdf5: an attribute message whose parts run past it is refused before libhdf5 decodes it",
          "[io][hdf5]") {
  const std::string message = "corrupt HDF5 file: the object header of '/bearing1/acc', message of type 0x0c at "
                              "byte 1976: an attribute's dataspace runs past the message";
  for (const char* name : {"attribute_overrun.h5", "attribute_uaf.h5"}) {
    INFO(name);
    REQUIRE_THROWS_AS(io::read_recording(data / name), phm::invalid_argument);
    REQUIRE_THROWS_WITH(io::read_recording(data / name), Catch::Contains(std::string(name) + ": " + message));
    REQUIRE_THROWS_WITH(from_memory(data / name, "image.h5"), Catch::Contains("image.h5: " + message));
  }
}

// Valid files: attributes of every datatype class h5py writes, in version 1 object headers and in
// version 2 ones (libver "latest", where 14 attributes are stored densely), on the dataset and on
// its group. The walk refuses nothing and the group's sample_rate is found as before.
TEST_CASE("hdf5: attributes of every class h5py writes pass the header walk, v1 and v2 headers", "[io][hdf5]") {
  for (const char* name : {"attributes_v1.h5", "attributes_latest.h5"}) {
    INFO(name);
    for (const io::Recording& r : {io::read_recording(data / name), from_memory(data / name, name)}) {
      REQUIRE(r.table.names() == std::vector<std::string>{"x"});
      REQUIRE(r.table.rows() == 16);
      CHECK(r.table.column("x")(15) == 15.0);
      REQUIRE(r.sample_rate.has_value());
      CHECK(*r.sample_rate == 1000.0);
      CHECK(r.rate_origin == "HDF5 attribute sample_rate of '/run'");
    }
  }
}
