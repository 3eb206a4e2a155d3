// Readers against files written by the reference tools (tests/data/io/make_fixtures.py).
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
namespace io = phm::io;

namespace {
const fs::path data = fs::path(PHM_TEST_DATA_DIR) / "io";

// The closed forms of make_fixtures.py.
double x_of(int k) { return std::sin(0.01 * k * (k + 1)) + 0.001 * k; }
double y_of(int k) { return std::cos(0.02 * k); }

void check_xy(const phm::Vector& x, const phm::Vector& y, double tol) {
  REQUIRE(x.size() == 64);
  REQUIRE(y.size() == 64);
  for (int k = 0; k < 64; ++k) {
    CHECK(std::abs(x[k] - x_of(k)) <= tol);
    CHECK(std::abs(y[k] - y_of(k)) <= tol);
  }
}
const double libm = 1e-15;  // NumPy's and this libm's sin/cos may differ in the last bit
}  // namespace

TEST_CASE("npy: plain, 2-D, Fortran order, big-endian float32, int16, structured", "[io][npy]") {
  const phm::Vector x = io::read_table(data / "plain_f8.npy").column("1");
  const io::Table m = io::read_table(data / "matrix_f8.npy");
  REQUIRE(m.names() == std::vector<std::string>{"1", "2"});
  check_xy(m.column("1"), m.column("2"), libm);
  CHECK(m.column("1") == x);
  const io::Table f = io::read_table(data / "matrix_fortran.npy");
  CHECK(f.column("1") == m.column("1"));
  CHECK(f.column("2") == m.column("2"));
  const io::Table be = io::read_table(data / "matrix_f4_be.npy");
  for (int k = 0; k < 64; ++k) CHECK(be.column("2")[k] == static_cast<double>(static_cast<float>(m.column("2")[k])));
  const io::Table ints = io::read_table(data / "ints_i2.npy");
  CHECK(ints.column("1")[0] == -10.0);
  CHECK(ints.column("1")[63] == 53.0);
  const io::Table s = io::read_table(data / "structured.npy");
  REQUIRE(s.names() == std::vector<std::string>{"rms", "mode", "n"});
  CHECK(s.column("rms")[3] == 3.5);
  CHECK(s.text("mode") == std::vector<std::string>{"M0", "M1", "007", "\xC3\xA9"});
  CHECK(s.column("n")[1] == 2.0);
}

TEST_CASE("npy: write then read back; numpy-compatible header", "[io][npy]") {
  io::Table t;
  phm::Vector v(3);
  v << 0.1, -2.5, 1e-300;
  t.add_column("rms", v);
  t.add_column("label", std::vector<std::string>{"a", "007", "\xC3\xA9t\xC3\xA9"});
  const std::string bytes = io::format_npy(t);
  CHECK(bytes.substr(0, 6) == "\x93NUMPY");
  const std::size_t header_end = 10 + (static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8);
  CHECK(header_end % 64 == 0);
  const io::Table back = io::table_from_npy(io::parse_npy(bytes), "", "mem");
  CHECK(back.column("rms") == v);
  CHECK(back.text("label") == t.text("label"));
  phm::Matrix m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const io::NpyArray a = io::parse_npy(io::format_npy(m));
  REQUIRE(a.shape == std::vector<std::size_t>{2, 3});
  CHECK(a.values == std::vector<double>{1, 2, 3, 4, 5, 6});
}

TEST_CASE("npy: corrupt inputs give one clear error", "[io][npy]") {
  REQUIRE_THROWS_WITH(io::read_npy(data / "truncated.npy"), Catch::Contains("truncated (1016 bytes for shape (64,2,), 1024 expected)"));
  REQUIRE_THROWS_WITH(io::read_npy(data / "complex.npy"), Catch::Contains("unsupported .npy dtype '<c16'"));
  REQUIRE_THROWS_WITH(io::parse_npy("hello", "h"), Catch::Contains("h: not a .npy file"));
  const std::string dict = "{'descr': '<f8', 'shape': (1,)}\n";  // no 'fortran_order'
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(dict.size()) + '\0' + dict + "12345678";
  REQUIRE_THROWS_WITH(io::parse_npy(bytes, "h"), Catch::Contains("malformed .npy header") && Catch::Contains("required"));
}

TEST_CASE("npz: stored and compressed archives from numpy.savez", "[io][npz]") {
  for (const char* name : {"arrays.npz", "arrays_compressed.npz"}) {
    const io::Table t = io::read_table(data / name);
    REQUIRE(t.names() == std::vector<std::string>{"x", "y"});
    check_xy(t.column("x"), t.column("y"), libm);
    io::ReadOptions o;
    o.variables = {"y"};
    CHECK(io::read_table(data / name, o).names() == std::vector<std::string>{"y"});
  }
}

TEST_CASE("mat: v5 from scipy.io.savemat and v7.3 (HDF5); variables by name or suffix", "[io][mat]") {
  const io::Table all = io::read_table(data / "cwru_like.mat");
  // The scalar RPM and the text label are left out; the two 64-sample channels stay.
  REQUIRE(all.names().size() == 2);
  check_xy(all.column("X097_DE_time"), all.column("X097_FE_time"), libm);
  const phm::Vector exact = io::read_table(data / "plain_f8.npy").column("1");
  io::ReadOptions o;
  o.variables = {"_DE_time"};
  const io::Table de = io::read_table(data / "cwru_like.mat", o);
  REQUIRE(de.names() == std::vector<std::string>{"X097_DE_time"});
  CHECK(de.column("X097_DE_time") == exact);
  o.variables = {"_time"};
  REQUIRE_THROWS_WITH(io::read_table(data / "cwru_like.mat", o), Catch::Contains("matches several"));
  o.variables = {"_BA_time"};
  REQUIRE_THROWS_WITH(io::read_table(data / "cwru_like.mat", o),
                      Catch::Contains("no variable named '_BA_time' nor one ending with it") && Catch::Contains("X097RPM"));
  o.variables = {"label"};
  REQUIRE_THROWS_WITH(io::read_table(data / "cwru_like.mat", o), Catch::Contains("not a real numeric"));
  o.variables = {"X105_DE_time"};
  const io::Table v73 = io::read_table(data / "v73_like.mat", o);
  CHECK(v73.column("X105_DE_time") == exact);
  REQUIRE_THROWS_WITH(io::read_table(data / "not_a_mat.mat"), Catch::Contains("not a MATLAB .mat file"));
}

TEST_CASE("hdf5: dataset by path, sample rate attribute of the dataset", "[io][hdf5]") {
  io::ReadOptions o;
  o.variables = {"/bearing1/acc"};
  const io::Recording r = io::read_recording(data / "recording.h5", o);
  REQUIRE(r.table.names() == std::vector<std::string>{"acc:1", "acc:2"});
  CHECK(r.table.column("acc:1") == io::read_table(data / "plain_f8.npy").column("1"));
  REQUIRE(r.sample_rate);
  CHECK(*r.sample_rate == 25600.0);
  CHECK(io::sample_rate(r, 0.0, "t", "test") == 25600.0);
  REQUIRE_THROWS_WITH(io::sample_rate(r, 1000.0, "t", "test"), Catch::Contains("disagrees"));
  o.variables = {"bearing1/temp"};
  const io::Recording temp = io::read_recording(data / "recording.h5", o);
  CHECK(temp.table.rows() == 10);
  CHECK_FALSE(temp.sample_rate);
  o.variables = {"/text"};
  REQUIRE_THROWS_WITH(io::read_table(data / "recording.h5", o), Catch::Contains("'/text' is not numeric"));
  o.variables = {"/nope"};
  REQUIRE_THROWS_WITH(io::read_table(data / "recording.h5", o), Catch::Contains("no dataset named '/nope'"));
}

TEST_CASE("wav: int16 stereo and float32 mono from scipy.io.wavfile, rate from the header", "[io][wav]") {
  const io::Recording s = io::read_recording(data / "stereo_i16.wav");
  REQUIRE(s.table.names() == std::vector<std::string>{"1", "2"});
  REQUIRE(s.sample_rate);
  CHECK(*s.sample_rate == 8000.0);
  const phm::Vector x = io::read_table(data / "plain_f8.npy").column("1");
  // libsndfile scales integer PCM to [-1, 1): int16 / 32768.
  for (int k = 0; k < 64; ++k)
    CHECK(s.table.column("1")[k] == static_cast<double>(static_cast<std::int16_t>(x[k] * 10000)) / 32768.0);
  const io::Recording m = io::read_recording(data / "mono_f32.wav");
  CHECK(*m.sample_rate == 12000.0);
  for (int k = 0; k < 64; ++k) CHECK(m.table.column("1")[k] == static_cast<double>(static_cast<float>(x[k])));
  REQUIRE_THROWS_WITH(io::read_table(data / "truncated.wav"), Catch::Contains("truncated.wav"));
}

TEST_CASE("sample rate: explicit, uniform time column, gaps refused with the row, never a default", "[io][rate]") {
  io::Recording r;
  phm::Vector t(5);
  t << 0.0, 0.001, 0.002, 0.003, 0.004;
  r.table.add_column("t", t);
  CHECK(std::abs(io::sample_rate(r, 0.0, "t", "w") - 1000.0) <= 1e-9);
  CHECK(io::sample_rate(r, 2000.0, "t", "w") == 2000.0);
  phm::Vector gap(5);
  gap << 0.0, 0.001, 0.002, 0.102, 0.103;
  io::Recording g;
  g.table.add_column("t", gap);
  REQUIRE_THROWS_WITH(io::sample_rate(g, 0.0, "t", "w"), Catch::Contains("from data row 3 to row 4"));
  io::Recording none;
  none.table.add_column("x", t);
  REQUIRE_THROWS_WITH(io::sample_rate(none, 0.0, "t", "w"), Catch::Contains("give --fs"));
  REQUIRE_THROWS_WITH(io::sample_rate(none, -1.0, "t", "w"), Catch::Contains("--fs must be a positive"));
}

TEST_CASE("npy: an empty text cell round trips (fuzz finding: memcpy from an empty code-point buffer)", "[io][npy]") {
  // Found by fuzz_npy: an empty string's code points have no storage, and copying zero bytes from a
  // null pointer is undefined behaviour (UBSan stops the sanitizer build here without the fix).
  io::Table t;
  phm::Vector v(2);
  v << 1.0, 2.0;
  t.add_column("rms", v);
  t.add_column("label", std::vector<std::string>{"", "x"});
  const io::Table back = io::table_from_npy(io::parse_npy(io::format_npy(t)), "", "mem");
  CHECK(back.text("label") == t.text("label"));
  CHECK(back.column("rms") == v);
}

TEST_CASE("npy: a (0, 3) array reads as three empty columns (fuzz finding: column offsets on no storage)", "[io][npy]") {
  const io::Table back = io::table_from_npy(io::parse_npy(io::format_npy(phm::Matrix(0, 3))), "", "mem");
  CHECK(back.column("1").size() == 0);
  CHECK(back.column("3").size() == 0);
}

TEST_CASE("read_table: headerless and ';' text through the delimited reader; formats by name", "[io][formats]") {
  const fs::path dir = fs::temp_directory_path() / "phm_formats_test";
  fs::create_directories(dir);
  std::ofstream(dir / "acc.csv") << "9,39,39,65664,0.552,-0.146\n9,39,39,65703,0.501,-0.48\n";
  const io::Table t = io::read_table(dir / "acc.csv");
  REQUIRE(t.names().size() == 6);
  CHECK(t.column("6")[1] == -0.48);
  CHECK(io::resolve_column(t, "5", "w") == "5");
  CHECK(io::parse_format("H5") == io::Format::hdf5);
  REQUIRE_THROWS_WITH(io::parse_format("xls"), Catch::Contains("unknown format 'xls'"));
  REQUIRE_THROWS_WITH(io::format_of("a.xlsx"), Catch::Contains("unknown file extension '.xlsx'"));
  io::write_table(dir / "t.npy", t);
  CHECK(io::read_table(dir / "t.npy").column("5") == t.column("5"));
  fs::remove_all(dir);
}
