// phm::fleet snapshot folders on the shipped FEMTO fixtures (tests/data/fleet/README.md).
#include <phm/fleet.hpp>
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using phm::fleet::SnapshotOptions;

namespace {

const fs::path data = fs::path(PHM_TEST_DATA_DIR) / "fleet";
const std::vector<fs::path> femto_units = {data / "femto" / "Bearing1_1", data / "femto" / "Bearing2_1",
                                           data / "femto" / "Bearing3_1"};

/// A scratch folder, emptied on creation.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / std::string("phm_fleet_test_").append(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void copy_unit(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) fs::copy_file(e.path(), to / e.path().filename());
}

bool same_bytes(const phm::Matrix& a, const phm::Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::equal(a.data(), a.data() + a.size(), b.data(), [](double x, double y) {
           return std::memcmp(&x, &y, sizeof x) == 0;
         });
}

}  // namespace

TEST_CASE("glob_match and natural_less", "[fleet][unit]") {
  using phm::fleet::glob_match;
  using phm::fleet::natural_less;
  CHECK(glob_match("acc_*.csv", "acc_00012.csv"));
  CHECK(glob_match("acc_*.csv", "acc_.csv"));
  CHECK_FALSE(glob_match("acc_*.csv", "temp_00001.csv"));
  CHECK_FALSE(glob_match("acc_*.csv", "acc_1.csv.bak"));
  CHECK(glob_match("a?c*x*y", "abcxxy"));
  CHECK_FALSE(glob_match("a?c", "ac"));
  CHECK(natural_less("acc_2.csv", "acc_10.csv"));
  CHECK_FALSE(natural_less("acc_10.csv", "acc_2.csv"));
  CHECK(natural_less("acc_00002.csv", "acc_10.csv"));
  CHECK(natural_less("a", "ab"));
  CHECK_FALSE(natural_less("acc_7.csv", "acc_7.csv"));
}

TEST_CASE("snapshot files are matched by the glob and ordered naturally", "[fleet][unit]") {
  const auto files = phm::fleet::snapshot_files(femto_units[0], "acc_*.csv");
  REQUIRE(files.size() == 16);
  for (std::size_t k = 0; k < files.size(); ++k)
    CHECK(files[k].filename().string() == std::string("acc_").append(std::to_string(k + 1)).append(".csv"));
}

TEST_CASE("snapshot features match an independent NumPy computation", "[fleet][unit]") {
  // Bearing1_1 fixture acc_10.csv (FEMTO columns 5, 6: horizontal, vertical acceleration [g]);
  // reference values: numpy mean, sqrt(mean(x²)), m4/m2², max|x|, max − min of np.loadtxt columns.
  const phm::Matrix x = phm::fleet::read_snapshot(femto_units[0] / "acc_10.csv", {"5", "6"});
  REQUIRE(x.rows() == 128);
  REQUIRE(x.cols() == 2);
  struct Ref {
    double mean, rms, kurtosis, peak, p2p;
  };
  const Ref refs[2] = {{0.021578125000000004, 0.4394640556973915, 2.667797632681724, 1.143, 2.009},
                       {0.036421875000000006, 0.7270004405947771, 5.159739778240835, 2.544, 4.936}};
  const auto& names = phm::fleet::snapshot_feature_names();
  auto at = [&](const phm::Vector& f, const char* n) {
    return f(std::find(names.begin(), names.end(), n) - names.begin());
  };
  for (int c = 0; c < 2; ++c) {
    const phm::Vector f = phm::fleet::snapshot_features(x.col(c));
    REQUIRE(f.size() == static_cast<phm::Index>(names.size()));
    CHECK(std::abs(at(f, "mean") - refs[c].mean) <= 1e-14);
    CHECK(std::abs(at(f, "rms") - refs[c].rms) <= 1e-14);
    CHECK(std::abs(at(f, "kurtosis") - refs[c].kurtosis) <= 1e-12);
    CHECK(at(f, "peak") == refs[c].peak);  // an input value, exactly
    CHECK(std::abs(at(f, "peak_to_peak") - refs[c].p2p) <= 1e-15);
  }
}

TEST_CASE("snapshot folders: names, times, one row per file, identical bytes for any thread count", "[fleet][unit]") {
  std::size_t last_done = 0, calls = 0;
  SnapshotOptions options{.columns = {"5", "6"}, .interval = 10.0, .threads = 1};
  options.progress = [&](std::string_view stage, std::size_t done, std::size_t total) {
    CHECK(stage == "snapshots");
    CHECK(total == 38);
    last_done = done;
    ++calls;
  };
  const auto one = phm::fleet::read_snapshot_folders(femto_units, options);
  CHECK(last_done == 38);
  CHECK(calls >= 1);
  REQUIRE(one.units.size() == 3);
  CHECK(one.units[1].name == "Bearing2_1");
  REQUIRE(one.feature_names.size() == 2 * phm::fleet::snapshot_feature_names().size());
  CHECK(one.feature_names.front() == "c5_mean");
  CHECK(one.feature_names.back() == "c6_peak");
  const phm::Index counts[] = {16, 12, 10};
  for (std::size_t u = 0; u < 3; ++u) {
    REQUIRE(one.units[u].time.size() == counts[u]);
    CHECK(one.units[u].time(0) == 0.0);
    CHECK(one.units[u].time(counts[u] - 1) == 10.0 * static_cast<double>(counts[u] - 1));
  }
  // row k of a unit is the features of its k-th file in natural order
  const phm::Matrix x = phm::fleet::read_snapshot(femto_units[0] / "acc_10.csv", {"5", "6"});
  const phm::Vector f6 = phm::fleet::snapshot_features(x.col(1));
  const auto d = static_cast<phm::Index>(phm::fleet::snapshot_feature_names().size());
  CHECK(same_bytes(one.units[0].features.row(9).tail(d), f6.transpose()));
  for (unsigned threads : {2u, 3u, 0u}) {
    options.threads = threads;
    options.progress = {};
    const auto many = phm::fleet::read_snapshot_folders(femto_units, options);
    for (std::size_t u = 0; u < 3; ++u) CHECK(same_bytes(one.units[u].features, many.units[u].features));
  }
}

TEST_CASE("snapshot files with a semicolon-delimited header are read by column name", "[fleet][unit]") {
  const auto by_index = phm::fleet::read_snapshot_folders({femto_units[2]}, {.columns = {"5", "6"}, .threads = 2});
  const auto by_name = phm::fleet::read_snapshot_folders({data / "header_semicolon" / "Bearing3_1"},
                                                         {.columns = {"horiz", "vert"}, .threads = 2});
  CHECK(by_name.feature_names.front() == "horiz_mean");
  CHECK(same_bytes(by_index.units[0].features, by_name.units[0].features));
  // 1-based indices also work on files with a header
  const auto idx_hdr = phm::fleet::read_snapshot_folders({data / "header_semicolon" / "Bearing3_1"},
                                                         {.columns = {"5", "6"}, .threads = 1});
  CHECK(same_bytes(by_index.units[0].features, idx_hdr.units[0].features));
}

TEST_CASE("snapshot folders: bad input names the folder, file and line", "[fleet][unit]") {
  using phm::fleet::read_snapshot_folders;
  const SnapshotOptions options{.columns = {"5", "6"}, .threads = 2};
  const fs::path empty = scratch("empty");
  CHECK_THROWS_WITH(read_snapshot_folders({empty}, options), Catch::Contains("is empty") && Catch::Contains("empty"));
  CHECK_THROWS_WITH(read_snapshot_folders({femto_units[0]}, {.pattern = "vib_*.csv"}),
                    Catch::Contains("no file") && Catch::Contains("vib_*.csv"));
  CHECK_THROWS_WITH(read_snapshot_folders({data / "missing"}, options), Catch::Contains("not a directory"));

  const fs::path single = scratch("single");
  fs::copy_file(femto_units[0] / "acc_1.csv", single / "acc_1.csv");
  CHECK_THROWS_WITH(read_snapshot_folders({single}, options), Catch::Contains("single snapshot"));

  CHECK_THROWS_WITH(read_snapshot_folders({femto_units[0]}, {.columns = {"7"}}),
                    Catch::Contains("acc_1.csv") && Catch::Contains("column index 7 out of range"));
  CHECK_THROWS_WITH(read_snapshot_folders({femto_units[0]}, {.columns = {"horiz"}}), Catch::Contains("no column named 'horiz'"));

  const fs::path nan = scratch("nan");
  copy_unit(femto_units[0], nan / "unit");
  {
    std::ofstream f(nan / "unit" / "acc_4.csv", std::ios::app);
    f << "9,39,39,65664,nan,-0.146\n";
  }
  CHECK_THROWS_WITH(read_snapshot_folders({nan / "unit"}, options),
                    Catch::Contains("acc_4.csv' line 129 column 5") && Catch::Contains("not a finite number"));

  const fs::path ragged = scratch("ragged");
  copy_unit(femto_units[0], ragged / "unit");
  {
    std::ofstream f(ragged / "unit" / "acc_3.csv", std::ios::app);
    f << "9,39,39,0.552,-0.146\n";
  }
  CHECK_THROWS_WITH(read_snapshot_folders({ragged / "unit"}, options),
                    Catch::Contains("acc_3.csv' line 129: 5 fields"));

  const fs::path channels = scratch("channels");
  copy_unit(femto_units[0], channels / "unit");
  {
    std::ofstream f(channels / "unit" / "acc_8.csv", std::ios::trunc);
    for (int i = 0; i < 10; ++i) f << "9,39,39,65664,0.5,-0.1,0.2\n";
  }
  CHECK_THROWS_WITH(read_snapshot_folders({channels / "unit"}, options),
                    Catch::Contains("acc_8.csv' has 7 columns") && Catch::Contains("acc_1.csv"));

  CHECK_THROWS_WITH(read_snapshot_folders({femto_units[0]}, {.interval = 0.0}), Catch::Contains("interval"));
  CHECK_THROWS_WITH(read_snapshot_folders({femto_units[0]}, {.sampling_rate = -1.0}), Catch::Contains("sampling_rate"));
}
