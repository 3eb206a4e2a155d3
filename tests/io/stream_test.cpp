// Chunked reading and streamed writing (phm/io/stream.hpp): every chunking gives the whole-file
// table, quoted records across block ends, the file's own line numbers in errors, .npy headers
// rewritten in place.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
namespace io = phm::io;

namespace {

const fs::path data = fs::path(PHM_TEST_DATA_DIR) / "io";

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path p = fs::temp_directory_path() / (std::string("phm_stream_test_").append(name));
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

/// All chunks of `path` with `rows` per chunk, gathered (text cells and numbers) for comparison.
std::vector<std::vector<std::string>> cells_by_chunks(const fs::path& path, std::size_t rows, bool& streamed) {
  io::ChunkReader r(path, {}, rows);
  streamed = r.streamed();
  std::vector<std::vector<std::string>> cols;
  io::Table chunk;
  while (r.next(chunk)) {
    CHECK(chunk.rows() <= rows);
    if (cols.empty()) cols.resize(chunk.cols());
    for (std::size_t j = 0; j < chunk.cols(); ++j)
      for (auto& c : chunk.text(chunk.names()[j])) cols[j].push_back(std::move(c));
  }
  return cols;
}

std::vector<std::vector<std::string>> cells_whole(const fs::path& path) {
  const io::Table t = io::read_table(path);
  std::vector<std::vector<std::string>> cols;
  for (const auto& n : t.names()) cols.push_back(t.text(n));
  return cols;
}

}  // namespace

TEST_CASE("ChunkReader: any chunk size gives the whole-file CSV, quoted records across chunks", "[io][stream]") {
  std::ostringstream os;
  os << "label,\"x\",y\n";  // (layout detection samples the first lines: keep those plain)
  for (int i = 0; i < 50; ++i) {
    if (i % 7 == 3 && i > 8) os << "\"multi\nline, " << i << "\"";
    else os << "m" << i % 3;
    os << "," << 0.5 * i << "," << i * i << "\n";
    if (i == 20) os << "\n";  // a blank line is skipped
  }
  const std::string csv = os.str();
  const fs::path p = temp_file("quoted.csv", csv);
  const auto whole = cells_whole(p);
  for (const std::size_t rows : {1u, 2u, 7u, 49u, 50u, 1000u}) {
    bool streamed = false;
    CHECK(cells_by_chunks(p, rows, streamed) == whole);
    CHECK(streamed);
  }
  fs::remove(p);
}

TEST_CASE("ChunkReader: errors give the file's own line numbers", "[io][stream]") {
  std::ostringstream os;
  os << "a,b\n";
  for (int i = 0; i < 30; ++i) os << i << "," << i << "\n";
  os << "1,2,3\n";  // line 32
  const std::string csv = os.str();
  const fs::path p = temp_file("bad.csv", csv);
  io::ChunkReader r(p, {}, 8);
  io::Table chunk;
  CHECK_THROWS_WITH([&] { while (r.next(chunk)) {} }(), Catch::Contains("line 32 has 3 fields"));
  CHECK_THROWS_WITH(io::read_table(p), Catch::Contains("line 32 has 3 fields"));
  fs::remove(p);
}

TEST_CASE("ChunkReader: .npy in chunks equals the whole array; other formats are handed out whole",
          "[io][stream]") {
  for (const char* name : {"structured.npy", "matrix_f8.npy", "plain_f8.npy", "ints_i2.npy"}) {
    REQUIRE(fs::exists(data / name));
    bool streamed = false;
    CHECK(cells_by_chunks(data / name, 5, streamed) == cells_whole(data / name));
    CHECK(streamed);
  }
  bool streamed = true;
  CHECK(cells_by_chunks(data / "matrix_fortran.npy", 5, streamed) == cells_whole(data / "matrix_fortran.npy"));
  CHECK_FALSE(streamed);
}

TEST_CASE("ChunkWriter: streamed .csv and .npy equal write_table of the whole", "[io][stream]") {
  io::Table t;
  phm::Vector a(10), b(10);
  for (int i = 0; i < 10; ++i) {
    a[i] = 0.1 * i;
    b[i] = -1e300 * i;
  }
  t.add_column("a", a);
  t.add_column("b", b);
  const fs::path csv = fs::temp_directory_path() / "phm_stream_test_out.csv";
  const fs::path npy = fs::temp_directory_path() / "phm_stream_test_out.npy";
  for (const fs::path& p : {csv, npy}) {
    io::write_file_streamed(p, [&](io::OutputStream& s) {
      io::ChunkWriter w(s, io::format_of(p));
      w.write(io::slice_rows(t, 0, 3));
      w.write(io::slice_rows(t, 3, 10));
      w.finish();
    });
    const io::Table back = io::read_table(p);
    CHECK(back.names() == t.names());
    CHECK((back.column("a") - a).cwiseAbs().maxCoeff() == 0.0);
    CHECK((back.column("b") - b).cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK(io::read_file(csv) == io::format_csv(t));
  const io::NpyArray arr = io::read_npy(npy);
  CHECK(arr.shape == std::vector<std::size_t>{10});
  // A producer that fails leaves no file.
  const fs::path failed = fs::temp_directory_path() / "phm_stream_test_failed.csv";
  fs::remove(failed);
  CHECK_THROWS(io::write_file_streamed(failed, [&](io::OutputStream& s) {
    s.write("a\n1\n");
    throw phm::invalid_argument("stop");
  }));
  CHECK_FALSE(fs::exists(failed));
  io::Table text;
  text.add_column("label", std::vector<std::string>{"x"});
  CHECK_THROWS_WITH(io::write_file_streamed(npy, [&](io::OutputStream& s) {
    io::ChunkWriter w(s, io::Format::npy);
    w.write(text);
  }), Catch::Contains("text"));
  fs::remove(csv);
  fs::remove(npy);
}

TEST_CASE("ChunkReader: CSV chunks whose byte size changes a lot from one chunk to the next", "[io][stream]") {
  // Each chunk's read is sized from the previous chunk: here short rows, then rows 200 times
  // longer (the estimate falls far short), then short again (it overshoots); every chunking must
  // still give the whole-file table, and no chunk more rows than asked.
  std::ostringstream os;
  os << "label,x\n";
  const std::string long_label(2000, 'w');
  for (int i = 0; i < 3000; ++i) {
    os << (i >= 1000 && i < 2000 ? long_label : std::string("s")) << i % 10 << "," << 0.25 * i << "\n";
  }
  const fs::path p = temp_file("varying.csv", os.str());
  const auto whole = cells_whole(p);
  REQUIRE(whole.size() == 2);
  REQUIRE(whole[0].size() == 3000);
  for (const std::size_t rows : {999u, 1000u, 1500u, 4000u}) {
    bool streamed = false;
    CHECK(cells_by_chunks(p, rows, streamed) == whole);
    CHECK(streamed);
  }
  fs::remove(p);
}
