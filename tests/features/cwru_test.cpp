// A CWRU-style MAT-file to a features table, against scipy.io.loadmat + NumPy/SciPy
// (tests/data/features/make_cwru.py). This is the path of
//   phm features --in cwru_small.mat --column _DE_time --fs 12000 --window 1024 --hop 1024
//     --features <22 names> --bearing 9,7.94,39.04 --shaft-hz 29.95
#include <phm/features.hpp>
#include <phm/io.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

TEST_CASE("CWRU-style .mat: 22 features equal scipy.io.loadmat + NumPy to 1e-12", "[features][spectral][mat]") {
  using namespace phm;
  const std::string dir = std::string(PHM_TEST_DATA_DIR) + "/features/";
  const nlohmann::json ref = io::read_json(dir + "cwru_reference.json");
  io::ReadOptions read;
  read.variables = {"_DE_time"};  // CWRU names differ per file: the suffix selects X105_DE_time
  const io::Recording rec = io::read_recording(dir + "cwru_small.mat", read);
  const std::string column = io::resolve_column(rec.table, "_DE_time", "test");
  CHECK(column == "X105_DE_time");
  features::SpectralOptions o;
  o.sampling_rate = ref["fs"].get<double>();
  const auto& g = ref["geometry"];
  o.bearing = features::BearingGeometry{g["balls"].get<int>(), g["ball_diameter"].get<double>(),
                                        g["pitch_diameter"].get<double>(), g["contact_angle_deg"].get<double>()};
  o.shaft_hz = ref["shaft_hz"].get<double>();
  const Index window = ref["window"].get<Index>();
  const auto names = ref["names"].get<std::vector<std::string>>();
  const auto fm = features::extract_named(rec.table.column(column), {window, window}, names, o);
  const Matrix expected = phm_test::to_matrix(ref["features"]);
  REQUIRE(fm.rows() == expected.rows());
  REQUIRE(fm.cols() == 22);
  // Relative to max(1, |value|): the bearing energies are O(0.1), the frequencies O(1e3).
  CHECK(phm_test::max_rel_error(fm.values, expected) <= 1e-12);
}
