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
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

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
TEST_CASE("hdf5: an attribute message whose parts run past it is refused before libhdf5 decodes it", "[io][hdf5]") {
  const std::string message =
      "corrupt HDF5 file: the object header of '/bearing1/acc', message of type 0x0c at "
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

// A valid file whose values hold the bytes of a local heap header declaring 2^60 bytes
// (make_heap_lookalike_h5.py). The former scan of the whole file for "HEAP" refused it; the heaps
// checked now are those the groups' symbol table messages name, so it reads, values bit for bit.
TEST_CASE("hdf5: values that look like a local heap header do not make a valid file refused", "[io][hdf5]") {
  const unsigned char header[16] = {'H', 'E', 'A', 'P', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x10};
  double expected[2];
  std::memcpy(expected, header, sizeof header);
  for (const io::Recording& r :
       {io::read_recording(data / "heap_lookalike.h5"), from_memory(data / "heap_lookalike.h5", "m")}) {
    REQUIRE(r.table.rows() == 8);
    const auto x = r.table.column("x");
    for (phm::Index i = 0; i < 8; ++i) CHECK(std::memcmp(&x(i), &expected[i % 2], 8) == 0);
    REQUIRE(r.sample_rate.has_value());
    CHECK(*r.sample_rate == 50.0);
  }
}

// The path reader maps the file for the header walk and lets libhdf5 read the values once; a pipe,
// which cannot be mapped nor opened twice, is read into memory and opened as an image. A missing
// file and a folder keep read_file's messages with the OS reason.
TEST_CASE("hdf5 path reader: a pipe is read once, a folder or a missing file is named with the OS reason",
          "[io][hdf5]") {
  const fs::path dir = fs::temp_directory_path() / ("phm-hdf5-path-" + std::to_string(::getpid()));
  fs::create_directories(dir / "folder.h5");
  const fs::path fifo = dir / "pipe.h5";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const std::vector<std::byte> bytes = bytes_of(data / "attributes_v1.h5");
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
  io::ReadOptions o;
  o.format = io::Format::hdf5;
  const io::Recording r = io::read_recording(fifo, o);
  writer.join();
  CHECK(r.table.rows() == 16);
  CHECK(r.sample_rate == std::optional<double>(1000.0));
  REQUIRE_THROWS_WITH(io::read_recording(dir / "folder.h5", o),
                      Catch::Contains("folder.h5': Is a directory (a folder was given where a file is expected)"));
  REQUIRE_THROWS_WITH(io::read_recording(dir / "missing.h5", o),
                      Catch::Contains("cannot open '" + (dir / "missing.h5").string() + "' for reading: No such file"));
  fs::remove_all(dir);
}

// A continuation message pointing back at its own chunk (make_attribute_h5.py): the chunks of one
// header add up to more than the file, so the walk stops instead of going round.
TEST_CASE("hdf5: an object header whose continuation loops back is refused", "[io][hdf5]") {
  const std::string message = "corrupt HDF5 file: the object header of '/bearing1/acc' (byte 1848): continuation "
                              "chunks that overlap or loop";
  REQUIRE_THROWS_WITH(io::read_recording(data / "continuation_loop.h5"),
                      Catch::Contains("continuation_loop.h5: " + message));
  REQUIRE_THROWS_WITH(from_memory(data / "continuation_loop.h5", "m.h5"), Catch::Contains("m.h5: " + message));
}

// Valid compressed datasets (make_filters_h5.py): every chunk inflates to a whole chunk, edge chunks
// included, so phm's inflation check refuses none and the values read are exact.
TEST_CASE("hdf5: valid deflate, shuffle and fletcher32 chunks pass the inflation check", "[io][hdf5]") {
  io::ReadOptions o;
  o.variables = {"gzip", "all"};
  const io::Table t = io::read_table(data / "filters.h5", o);
  REQUIRE(t.rows() == 1000);
  for (phm::Index i = 0; i < 1000; i += 111) {
    CHECK(t.column("gzip")(i) == static_cast<double>(i));
    CHECK(t.column("all")(i) == 3.0 * static_cast<double>(i));
  }
  o.variables = {"edges"};
  const io::Table e = io::read_table(data / "filters.h5", o);
  REQUIRE(e.rows() == 500);
  CHECK(e.column("edges:2")(499) == 999.0);
  CHECK(e.column("edges:1")(321) == 642.0);
  o.variables = {"fletcher", "shuffle"};  // pipelines without deflate: checked by their sizes alone
  const io::Table n = io::read_table(data / "filters.h5", o);
  REQUIRE(n.rows() == 1000);
  CHECK(n.column("fletcher")(999) == 999.0 / 4);
  CHECK(n.column("shuffle")(777) == 777.0);
}
