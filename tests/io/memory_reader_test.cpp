// io::read_recording(bytes, options, source), the in-memory entry point (docs/io.md, "Bytes in
// memory"): on every committed fixture it gives the recording the file reader gives (same column
// names, bit-identical values and text cells, same sampling rate), and corrupt buffers are refused
// with phm's exception and a message that starts with the source name.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace io = phm::io;

namespace {

const std::filesystem::path data = std::filesystem::path(PHM_TEST_DATA_DIR) / "io";
const std::filesystem::path corpus = std::filesystem::path(PHM_TEST_DATA_DIR) / ".." / ".." / "fuzz" / "corpus";

std::vector<std::byte> bytes_of(const std::filesystem::path& file) {
  const std::string s = io::read_file(file);
  const auto* p = reinterpret_cast<const std::byte*>(s.data());
  return {p, p + s.size()};
}

void check_same(const io::Recording& file, const io::Recording& memory) {
  REQUIRE(memory.table.names() == file.table.names());
  REQUIRE(memory.table.rows() == file.table.rows());
  for (std::size_t c = 0; c < file.table.names().size(); ++c) {
    const std::string& name = file.table.names()[c];
    REQUIRE(memory.table.is_numeric(c) == file.table.is_numeric(c));
    if (file.table.is_numeric(c)) {
      const phm::Vector a = file.table.column(name), b = memory.table.column(name);
      CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
    } else {
      CHECK(memory.table.text(name) == file.table.text(name));
    }
  }
  CHECK(memory.sample_rate == file.sample_rate);
  CHECK(memory.rate_origin == file.rate_origin);
}

struct Case {
  std::filesystem::path file;
  io::Format format;
  std::vector<std::string> variables;
};

}  // namespace

TEST_CASE("in-memory reader: the same recording as the file reader on every binary fixture", "[io][memory]") {
  const std::vector<Case> cases = {
      {data / "arrays.npz", io::Format::npz, {}},
      {data / "arrays_compressed.npz", io::Format::npz, {"y"}},
      {data / "cwru_like.mat", io::Format::mat, {}},
      {data / "cwru_like.mat", io::Format::mat, {"_DE_time"}},
      {data / "v73_like.mat", io::Format::mat, {"X105_DE_time"}},
      {data / "recording.h5", io::Format::hdf5, {}},
      {data / "recording.h5", io::Format::hdf5, {"/bearing1/acc"}},
      {data / "recording.h5", io::Format::hdf5, {"bearing1/temp"}},
      {data / "stereo_i16.wav", io::Format::wav, {}},
      {data / "mono_f32.wav", io::Format::wav, {}},
      {corpus / "sound" / "stereo_i16.flac", io::Format::flac, {}},
      {data / "plain_f8.npy", io::Format::npy, {}},
      {data / "structured.npy", io::Format::npy, {}},
      {data / "matrix_fortran.npy", io::Format::npy, {}},
  };
  for (const auto& c : cases) {
    INFO(c.file.filename().string() << " " << c.variables.size());
    io::ReadOptions o;
    o.variables = c.variables;
    const io::Recording file = io::read_recording(c.file, o);
    REQUIRE(file.table.rows() > 1);
    o.format = c.format;
    check_same(file, io::read_recording(bytes_of(c.file), o, c.file.filename().string()));
  }
}

TEST_CASE("in-memory reader: CSV text keeps its labels and its layout detection", "[io][memory]") {
  const std::string csv = "time,alpha,label\n0,1.5,007\n0.5,2.5,x\n1,3.5,007\n";
  const auto* p = reinterpret_cast<const std::byte*>(csv.data());
  io::ReadOptions o;
  o.format = io::Format::csv;
  const io::Recording r = io::read_recording(std::span(p, csv.size()), o, "blob.csv");
  REQUIRE(r.table.names() == std::vector<std::string>{"time", "alpha", "label"});
  CHECK(r.table.column("alpha")[2] == 3.5);
  CHECK(r.table.text("label") == std::vector<std::string>{"007", "x", "007"});
  const std::string semicolons = "1;2\n3;4\n";
  const io::Recording n =
      io::read_recording(std::span(reinterpret_cast<const std::byte*>(semicolons.data()), semicolons.size()), o, "s");
  CHECK(n.table.rows() == 2);
}

TEST_CASE("in-memory reader: corrupt and truncated buffers are refused with a message naming the source",
          "[io][memory]") {
  io::ReadOptions o;
  o.format = io::Format::automatic;
  const std::vector<std::byte> h5 = bytes_of(data / "recording.h5");
  REQUIRE_THROWS_WITH(io::read_recording(h5, o, "blob"),
                      Catch::StartsWith("blob: reading bytes in memory needs the format"));
  const std::vector<Case> cases = {
      {data / "arrays.npz", io::Format::npz, {}},        {data / "cwru_like.mat", io::Format::mat, {}},
      {data / "recording.h5", io::Format::hdf5, {}},     {data / "stereo_i16.wav", io::Format::wav, {}},
      {corpus / "sound" / "stereo_i16.flac", io::Format::flac, {}}, {data / "plain_f8.npy", io::Format::npy, {}},
  };
  for (const auto& c : cases) {
    const std::vector<std::byte> whole = bytes_of(c.file);
    o.format = c.format;
    // The empty buffer, garbage, and the first half of a valid file.
    const std::vector<std::byte> garbage(600, std::byte{0x5a});
    const std::vector<std::byte> half(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(whole.size() / 2));
    for (const auto& bad : {std::vector<std::byte>{}, garbage, half}) {
      INFO(c.file.filename().string() << " " << bad.size() << " bytes");
      // The file reader on the same bytes decides: both refuse with the same message after the
      // source name, or both read the same recording (libsndfile reads the frames a cut WAV holds).
      const std::filesystem::path copy =
          std::filesystem::temp_directory_path() / ("phm-memory-test" + c.file.extension().string());
      io::write_file_atomic(copy, std::string(reinterpret_cast<const char*>(bad.data()), bad.size()));
      std::string from_file, from_memory;
      try {
        const io::Recording r = io::read_recording(copy, o);
        check_same(r, io::read_recording(bad, o, "in-memory"));
        from_memory = from_file = "read";
      } catch (const phm::invalid_argument& e) {
        from_file = e.what();
        // The source name stands where the file reader names the file (also inside libmatio's text).
        for (auto at = from_file.find(copy.string()); at != std::string::npos; at = from_file.find(copy.string()))
          from_file.replace(at, copy.string().size(), "in-memory");
        REQUIRE_THROWS_AS(io::read_recording(bad, o, "in-memory"), phm::invalid_argument);
        try {
          (void)io::read_recording(bad, o, "in-memory");
        } catch (const phm::invalid_argument& m) {
          REQUIRE_THAT(m.what(), Catch::StartsWith("in-memory: "));
          from_memory = m.what();
        }
      }
      std::filesystem::remove(copy);
      CHECK(from_memory == from_file);
      if (bad.empty() || bad.size() == garbage.size()) CHECK(from_file != "read");
    }
  }
}

TEST_CASE("in-memory reader: the fuzzers' reproducers are refused as from a file", "[io][memory]") {
  io::ReadOptions o;
  o.format = io::Format::mat;
  REQUIRE_THROWS_WITH(io::read_recording(bytes_of(data / "corrupt_element_count.mat"), o, "m.mat"),
                      Catch::Equals("m.mat: corrupt .mat file: the element at byte 528 declares 1207663592 bytes, the "
                                    "file has 184 after it"));
  REQUIRE_THROWS_WITH(io::read_recording(bytes_of(data / "not_a_mat.mat"), o, "m.mat"),
                      Catch::Contains("m.mat: not a MATLAB .mat file"));
  o.format = io::Format::hdf5;
  REQUIRE_THROWS_WITH(io::read_recording(bytes_of(data / "corrupt_layout.h5"), o, "c.h5"),
                      Catch::Contains("c.h5: cannot open dataset"));
  o.format = io::Format::wav;
  REQUIRE_THROWS_WITH(io::read_recording(bytes_of(data / "truncated.wav"), o, "t.wav"), Catch::StartsWith("t.wav: "));
}

// Three .mat files found by fuzz_mat through the in-memory reader (docs/fuzzing.md, "Findings"),
// kept byte for byte (also in fuzz/corpus/mat/). Before the fixes libmatio allocated 3.0 GB and
// 3.9 GB for the first two and spent 30 s and 2 GB listing the third. Each is refused from a
// file and from memory with the same message, before libmatio reads it.
TEST_CASE("mat: sizes libmatio would trust are checked first (fuzz_mat findings)", "[io][mat][memory]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      // A v5 file whose header text says "MATLAB 4.0": libmatio goes by the version field, so must phm.
      {"mat_v5_header_text.mat", ": corrupt .mat file: the element at byte "},
      // A name subelement declaring 3,863,805,964 bytes inside a 320-byte array.
      {"mat_name_length.mat",
       ": corrupt .mat file: the subelement at byte 168 declares 3863805964 bytes, its array has 280 after it"},
      // A v4 sparse variable whose type is stored big endian as 2: libmatio reads the rest little
      // endian (M = 0), 0 x 545914880 and a 1.66 GB name (read big endian: 0 x 35360 triplets).
      {"mat_v4_sparse_shape.mat",
       ": corrupt .mat (v4) file: the variable at byte 0 declares 0 x 545914880 items and a 1660944384-byte name, "
       "the file has 277 after it"},
  };
  io::ReadOptions o;
  o.format = io::Format::mat;
  for (const auto& [name, message] : cases) {
    INFO(name);
    const std::filesystem::path file = data / name;
    REQUIRE_THROWS_AS(io::read_recording(file), phm::invalid_argument);
    REQUIRE_THROWS_WITH(io::read_recording(file), Catch::StartsWith(file.string() + message));
    REQUIRE_THROWS_WITH(io::read_recording(bytes_of(file), o, "m"), Catch::StartsWith("m" + message));
  }
}

// A dataset declaring 10^6 x 10^6 doubles in a 1,400-byte file (make_huge_shape.py): refused by
// the memory check on the declared shape, with the estimate, from a file and from memory.
TEST_CASE("hdf5: a declared shape beyond memory is refused with the estimate before the allocation",
          "[io][hdf5][memory]") {
  const std::filesystem::path file = data / "huge_shape.h5";
  REQUIRE(std::filesystem::file_size(file) < 4096);
  REQUIRE_THROWS_WITH(io::read_recording(file),
                      Catch::Contains("huge_shape.h5: dataset '/x' would need 16.0 TB but this machine has"));
  io::ReadOptions o;
  o.format = io::Format::hdf5;
  REQUIRE_THROWS_WITH(io::read_recording(bytes_of(file), o, "h"),
                      Catch::StartsWith("h: dataset '/x' would need 16.0 TB but this machine has"));
}
