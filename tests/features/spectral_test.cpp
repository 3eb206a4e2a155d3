// Spectral, envelope and bearing features against numpy.fft / scipy.signal.hilbert
// (tests/data/features/make_spectral.py) and closed forms.
#include <phm/features.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

namespace {

using namespace phm;
using phm_test::to_vector;

const nlohmann::json& ref() {
  static const nlohmann::json j = io::read_json(std::string(PHM_TEST_DATA_DIR) + "/features/spectral_reference.json");
  return j;
}

features::BearingGeometry cwru_drive_end() {
  const auto& g = ref()["geometry"];
  return {g["balls"].get<int>(), g["ball_diameter"].get<double>(), g["pitch_diameter"].get<double>(),
          g["contact_angle_deg"].get<double>()};
}

features::SpectralOptions reference_options() {
  features::SpectralOptions o;
  o.sampling_rate = ref()["fs"].get<double>();
  o.band_edges = ref()["edges"].get<std::vector<double>>();
  o.bearing = cwru_drive_end();
  o.shaft_hz = ref()["shaft_hz"].get<double>();
  o.harmonics = ref()["harmonics"].get<int>();
  return o;
}

double max_abs(const Vector& a, const Vector& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("bearing_frequencies: textbook formulas and the published CWRU 6205 ratios", "[features][spectral]") {
  const auto f = features::bearing_frequencies(cwru_drive_end(), 1.0);
  // CWRU bearing data centre, 6205-2RS JEM SKF: multiples of the shaft speed (published to 4-5
  // digits from a slightly different rounding of d and D, hence 5e-5).
  CHECK(std::abs(f.bpfi - 5.4152) <= 1e-4);
  CHECK(std::abs(f.bpfo - 3.5848) <= 1e-4);
  CHECK(std::abs(f.ftf - 0.39828) <= 5e-5);
  CHECK(std::abs(f.bsf - 2.3568) <= 1e-4);
  const auto& b = ref()["bearing"];
  const auto g = features::bearing_frequencies(cwru_drive_end(), ref()["shaft_hz"].get<double>());
  CHECK(std::abs(g.bpfo - b["bpfo"].get<double>()) <= 1e-12);
  CHECK(std::abs(g.bpfi - b["bpfi"].get<double>()) <= 1e-12);
  CHECK(std::abs(g.ftf - b["ftf"].get<double>()) <= 1e-12);
  CHECK(std::abs(g.bsf - b["bsf"].get<double>()) <= 1e-12);
  // Angular contact: r = d/D cos φ; BPFO + BPFI = n f_r whatever the angle, BPFO = n·FTF.
  features::BearingGeometry angular{12, 10.0, 50.0, 30.0};
  const auto a = features::bearing_frequencies(angular, 25.0);
  const double r = 0.2 * std::cos(std::numbers::pi / 6.0);
  CHECK(std::abs(a.bpfo - 6.0 * 25.0 * (1.0 - r)) <= 1e-12);
  CHECK(std::abs(a.bpfo + a.bpfi - 12.0 * 25.0) <= 1e-12);
  CHECK(std::abs(a.bpfo - 12.0 * a.ftf) <= 1e-12);
  CHECK(std::abs(a.bsf - 2.5 * 25.0 * (1.0 - r * r)) <= 1e-12);
  CHECK_THROWS_WITH(features::bearing_frequencies({0, 1.0, 5.0, 0.0}, 10.0), Catch::Contains("balls"));
  CHECK_THROWS_WITH(features::bearing_frequencies({9, 5.0, 5.0, 0.0}, 10.0), Catch::Contains("pitch_diameter"));
  CHECK_THROWS_WITH(features::bearing_frequencies({9, 1.0, 5.0, 90.0}, 10.0), Catch::Contains("contact_angle"));
  CHECK_THROWS_WITH(features::bearing_frequencies(angular, 0.0), Catch::Contains("shaft_hz"));
}

TEST_CASE("SpectrumAnalyzer::analytic_signal equals scipy.signal.hilbert to 1e-10", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  for (const char* which : {"even", "odd"}) {
    const Vector re = to_vector(ref()[std::string("hilbert_") + which + "_re"]);
    const Vector im = to_vector(ref()[std::string("hilbert_") + which + "_im"]);
    features::SpectrumAnalyzer a(re.size(), 1000.0);
    const Eigen::VectorXcd z = a.analytic_signal(x.head(re.size()));
    CHECK(max_abs(z.real(), re) <= 1e-10);
    CHECK(max_abs(z.imag(), im) <= 1e-10);
    CHECK(max_abs(a.envelope(x.head(re.size())), z.cwiseAbs()) == 0.0);
  }
}

TEST_CASE("SpectrumAnalyzer power and envelope spectra equal numpy.fft.rfft to 1e-12", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  const Index L = ref()["length"].get<Index>();
  features::SpectrumAnalyzer a(L, ref()["fs"].get<double>());
  const Vector p = a.power_spectrum(x.head(L));
  const Vector p_ref = to_vector(ref()["power0"]);
  REQUIRE(p.size() == p_ref.size());
  CHECK(max_abs(p, p_ref) <= 1e-12 * p_ref.maxCoeff());
  // Parseval: the one-sided power sums to the population variance.
  const double var = (x.head(L).array() - x.head(L).mean()).square().mean();
  CHECK(std::abs(p.sum() - var) <= 1e-13);
  const Vector e_ref = to_vector(ref()["envelope_power0"]);
  CHECK(max_abs(a.envelope_spectrum(x.head(L)), e_ref) <= 1e-12 * e_ref.maxCoeff());
  CHECK_THROWS_WITH(a.power_spectrum(x.head(L - 1)), Catch::Contains("samples"));
  CHECK_THROWS_AS(features::SpectrumAnalyzer(1, 10.0), invalid_argument);
}

TEST_CASE("envelope of a bin-aligned AM tone: closed form", "[features][spectral]") {
  // x = (1 + m cos 2π fm t) sin 2π fc t with fc and fm on the DFT grid: the envelope is exactly
  // 1 + m cos 2π fm t, its rms sqrt(1 + m²/2) and its spectrum m²/2 at fm only.
  const Index L = 512;
  const double fs = 5120.0, fc = 1000.0, fm = 100.0, m = 0.5;
  Vector x(L);
  for (Index i = 0; i < L; ++i) {
    const double t = static_cast<double>(i) / fs;
    x[i] = (1.0 + m * std::cos(2 * std::numbers::pi * fm * t)) * std::sin(2 * std::numbers::pi * fc * t);
  }
  features::SpectralOptions o;
  o.sampling_rate = fs;
  const auto fm_row = features::extract_named(x, {L, L}, {"envelope_rms", "envelope_peak_frequency"}, o);
  CHECK(std::abs(fm_row.values(0, 0) - std::sqrt(1.0 + m * m / 2.0)) <= 1e-12);
  CHECK(fm_row.values(0, 1) == fm);
  features::SpectrumAnalyzer a(L, fs);
  const Vector e = a.envelope_spectrum(x);
  const auto k = static_cast<Index>(fm * L / fs);
  CHECK(std::abs(e[k] - m * m / 2.0) <= 1e-12);
  CHECK(e.sum() - e[k] <= 1e-20);
}

TEST_CASE("extract_named equals numpy/scipy features, tail window included", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  const Index L = ref()["length"].get<Index>();
  const auto names = ref()["names"].get<std::vector<std::string>>();
  features::WindowOptions w{L, L, 0, features::Remainder::keep};
  const auto fm = features::extract_named(x, w, names, reference_options());
  const Matrix expected = phm_test::to_matrix(ref()["features_keep"]);
  REQUIRE(fm.rows() == 4);
  REQUIRE(fm.lengths.back() == 100);
  CHECK(fm.names == names);
  CHECK(phm_test::max_rel_error(fm.values, expected) <= 1e-10);
}

TEST_CASE("extract_named: time features and band powers are those of extract()", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  features::FeatureSet set = features::FeatureSet::extended(12000.0);
  set.band_edges = ref()["edges"].get<std::vector<double>>();
  const features::WindowOptions w{200, 150};
  const auto all = features::extract(x, w, set);
  const auto named = features::extract_named(x, w, all.names, reference_options());
  REQUIRE(named.names == all.names);
  for (Index j = 0; j < 13; ++j) CHECK((named.values.col(j) - all.values.col(j)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(phm_test::max_rel_error(named.values, all.values) <= 1e-12);
  CHECK(named.starts == all.starts);
}

TEST_CASE("extract_named refuses unknown, repeated and unconfigured names", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  features::SpectralOptions o;
  o.sampling_rate = 12000.0;
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {"rms", "rsm"}, o),
                    Catch::Contains("unknown feature 'rsm'") && Catch::Contains("crest_factor") &&
                        Catch::Contains("envelope_peak_frequency"));
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {"rms", "rms"}, o), Catch::Contains("twice"));
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {"bpfo_energy"}, o), Catch::Contains("bearing geometry"));
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {"band_power_0_500_hz"}, o), Catch::Contains("band edges"));
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {}, o), Catch::Contains("no feature"));
  o.sampling_rate = 0.0;
  CHECK_THROWS_WITH(features::extract_named(x, {256, 256}, {"spectral_centroid"}, o), Catch::Contains("sampling_rate"));
  // Time-domain features alone need no sampling rate.
  CHECK(features::extract_named(x, {256, 256}, {"kurtosis", "rms"}, o).cols() == 2);
  const auto known = features::known_feature_names(reference_options());
  CHECK(known.size() == 13 + 3 + 4 + 2 + 4);
}

TEST_CASE("extract_channels: channel-prefixed names, each channel as extract_named", "[features][spectral]") {
  const Vector x = to_vector(ref()["signal"]);
  Matrix two(x.size(), 2);
  two.col(0) = x;
  two.col(1) = 2.0 * x.reverse();
  const std::vector<std::string> names = {"rms", "spectral_centroid", "bpfi_energy"};
  const auto o = reference_options();
  const auto fm = features::extract_channels(two, {"h", "v"}, {256, 128}, names, o);
  CHECK(fm.names == std::vector<std::string>{"h_rms", "h_spectral_centroid", "h_bpfi_energy", "v_rms",
                                             "v_spectral_centroid", "v_bpfi_energy"});
  const auto h = features::extract_named(two.col(0), {256, 128}, names, o);
  const auto v = features::extract_named(two.col(1), {256, 128}, names, o);
  CHECK((fm.values.leftCols(3) - h.values).cwiseAbs().maxCoeff() == 0.0);
  CHECK((fm.values.rightCols(3) - v.values).cwiseAbs().maxCoeff() == 0.0);
  CHECK_THROWS_WITH(features::extract_channels(two, {"h"}, {256, 128}, names, o), Catch::Contains("channel names"));
}
