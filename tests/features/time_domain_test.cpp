#include <phm/features.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::features;

namespace {

/// Naive reference in long double, one formula per feature, straight from the definitions.
std::vector<double> naive_features(const Vector& x) {
  const auto n = static_cast<long double>(x.size());
  long double sum = 0, sq = 0, mx = x[0], mn = x[0], abs_sum = 0, sqrt_sum = 0;
  for (const double v : x) {
    sum += v;
    sq += static_cast<long double>(v) * v;
    mx = std::max<long double>(mx, v);
    mn = std::min<long double>(mn, v);
    abs_sum += std::fabs(static_cast<long double>(v));
    sqrt_sum += std::sqrt(std::fabs(static_cast<long double>(v)));
  }
  const long double mean = sum / n;
  long double m2 = 0, m3 = 0, m4 = 0;
  for (const double v : x) {
    const long double d = v - mean;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  const long double rms = std::sqrt(sq / n);
  const long double peak = std::max(std::fabs(mx), std::fabs(mn));
  return {static_cast<double>(mean),          static_cast<double>(rms),
          static_cast<double>(std::sqrt(m2)), static_cast<double>(m2),
          static_cast<double>(mx - mn),       static_cast<double>(mx),
          static_cast<double>(mn),            static_cast<double>(peak / rms),
          static_cast<double>(m3 / std::pow(m2, 1.5L)), static_cast<double>(m4 / (m2 * m2)),
          static_cast<double>(rms / (abs_sum / n)),     static_cast<double>(peak / (abs_sum / n)),
          static_cast<double>(peak / ((sqrt_sum / n) * (sqrt_sum / n)))};
}

Vector random_signal(Index n, std::uint64_t seed, double offset = 0.0) {
  phm::Rng rng(seed);
  Vector x(n);
  for (Index i = 0; i < n; ++i) x[i] = offset + phm::standard_normal(rng) + 0.5 * phm::uniform01(rng);
  return x;
}

FeatureSet shape_set() {
  FeatureSet s;
  s.shape_statistics = true;
  return s;
}

}  // namespace

TEST_CASE("FeatureSet: default names are the paper's eight in the reference scenario's order", "[features][unit]") {
  CHECK(FeatureSet{}.names() ==
        std::vector<std::string>{"mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor"});
  const auto ext = FeatureSet::extended(1000.0).names();
  REQUIRE(ext.size() == 19);
  CHECK(ext[8] == "skewness");
  CHECK(ext[12] == "clearance_factor");
  CHECK(ext[13] == "spectral_centroid");
  CHECK(ext[14] == "band_power_0_25_hz");
  CHECK(ext[18] == "band_power_200_500_hz");
  CHECK(FeatureSet::extended(1000.0).size() == 19);
  // At 200 Hz the default bands would exceed Nyquist: octaves below 100 Hz are used instead.
  const FeatureSet low = FeatureSet::extended(200.0);
  CHECK(low.band_edges.back() == 100.0);
  CHECK(low.band_edges.front() == 0.0);
}

TEST_CASE("extract: a sampled sine over whole periods matches the closed forms", "[features][reference]") {
  const double a = 2.5;
  const Index n = 1000;
  Vector x(n);
  for (Index i = 0; i < n; ++i) x[i] = a * std::sin(2.0 * std::numbers::pi * 10.0 * static_cast<double>(i) / 1000.0);
  FeatureSet set = FeatureSet::extended(1000.0);
  const FeatureMatrix fm = extract(x, {}, set);
  REQUIRE(fm.rows() == 10);
  REQUIRE(fm.cols() == 19);
  for (Index k = 0; k < fm.rows(); ++k) {
    // Sums of sin², sin⁴ over whole periods are exact (L/2, 3L/8); rounding of 100 terms stays < 1e-13.
    CHECK(std::abs(fm.values(k, 0)) < 1e-14);
    CHECK(fm.values(k, 1) == Approx(a / std::sqrt(2.0)).epsilon(1e-13));
    CHECK(fm.values(k, 2) == Approx(a / std::sqrt(2.0)).epsilon(1e-13));
    CHECK(fm.values(k, 3) == Approx(a * a / 2.0).epsilon(1e-13));
    CHECK(fm.values(k, 4) == Approx(2.0 * a).epsilon(1e-14));  // the peaks are sampled (n = 25, 75)
    CHECK(fm.values(k, 5) == Approx(a).epsilon(1e-14));
    CHECK(fm.values(k, 6) == Approx(-a).epsilon(1e-14));
    CHECK(fm.values(k, 7) == Approx(std::sqrt(2.0)).epsilon(1e-13));
    CHECK(std::abs(fm.values(k, 8)) < 1e-12);                      // skewness
    CHECK(fm.values(k, 9) == Approx(1.5).epsilon(1e-12));          // kurtosis of a sine
    CHECK(fm.values(k, 13) == Approx(10.0).epsilon(1e-10));        // centroid at the tone
    CHECK(fm.values(k, 14) == Approx(a * a / 2.0).epsilon(1e-12));  // all variance in 0–25 Hz
    CHECK(fm.values.row(k).tail(4).cwiseAbs().maxCoeff() < 1e-20);
  }
}

TEST_CASE("extract: a constant signal has zero spread and unit crest factor", "[features][unit]") {
  const Vector x = Vector::Constant(300, 0.1);
  const FeatureMatrix fm = extract(x, {}, FeatureSet::extended());
  for (Index k = 0; k < fm.rows(); ++k) {
    CHECK(fm.values(k, 0) == Approx(0.1).epsilon(1e-15));
    CHECK(fm.values(k, 1) == Approx(0.1).epsilon(1e-15));
    CHECK(fm.values(k, 2) < 1e-16);  // at most rounding of the mean
    CHECK(fm.values(k, 3) < 1e-32);
    CHECK(fm.values(k, 4) == 0.0);
    CHECK(fm.values(k, 7) == Approx(1.0).epsilon(1e-15));
    CHECK(fm.values(k, 8) == 0.0);  // degenerate-window rule, not 0/0
    CHECK(fm.values(k, 9) == 0.0);
    CHECK(fm.values(k, 10) == Approx(1.0).epsilon(1e-15));
    CHECK(fm.values(k, 11) == Approx(1.0).epsilon(1e-15));
    CHECK(fm.values(k, 12) == Approx(1.0).epsilon(1e-14));
  }
  const FeatureMatrix zero = extract(Vector::Zero(200), {}, FeatureSet::extended());
  CHECK(zero.values.allFinite());
  CHECK(zero.values.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("extract: a ±A square wave matches the closed forms", "[features][reference]") {
  const double a = 0.75;
  Vector x(400);
  for (Index i = 0; i < x.size(); ++i) x[i] = (i / 10) % 2 == 0 ? a : -a;  // period 20 samples
  const FeatureMatrix fm = extract(x, {}, shape_set());
  for (Index k = 0; k < fm.rows(); ++k) {
    const std::vector<double> expected = {0.0, a, a, a * a, 2 * a, a, -a, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0};
    for (Index j = 0; j < 13; ++j)  // exact in binary up to rounding of 100-term sums
      CHECK_THAT(fm.values(k, j), IsClose(expected[static_cast<std::size_t>(j)], {.abs = 1e-15, .rel = 1e-14}));
  }
}

TEST_CASE("extract: every feature equals a naive long-double implementation on random data", "[features][property]") {
  const Vector x = random_signal(2345, 7);
  const WindowOptions o{.length = 97, .hop = 61, .offset = 11, .remainder = Remainder::keep};
  const FeatureMatrix fm = extract(x, o, shape_set());
  REQUIRE(fm.rows() == static_cast<Index>(fm.starts.size()));
  REQUIRE(fm.lengths.back() < 97);  // the kept tail is there
  double worst = 0.0;
  for (Index k = 0; k < fm.rows(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const auto ref = naive_features(x.segment(fm.starts[ku], fm.lengths[ku]));
    for (std::size_t j = 0; j < ref.size(); ++j)
      worst = std::max(worst, std::abs(fm.values(k, static_cast<Index>(j)) - ref[j]) / std::max(1.0, std::abs(ref[j])));
  }
  // Double accumulation of ≤ 100 terms: relative error a few ulps times the term count.
  CHECK(worst < 1e-13);
}

TEST_CASE("extract: offset data keep their variance (two-pass with compensation)", "[features][property]") {
  const Vector x = random_signal(1000, 11, 1.0e6);
  const FeatureMatrix fm = extract(x, {}, shape_set());
  for (Index k = 0; k < fm.rows(); ++k) {
    const auto ref = naive_features(x.segment(100 * k, 100));
    // A one-pass Σx² − n μ² would lose all ~12 digits here; two passes keep ~1e-10 relative.
    CHECK(fm.values(k, 3) == Approx(ref[3]).epsilon(1e-9));
    CHECK_THAT(fm.values(k, 8), IsClose(ref[8], {.abs = 1e-8}));
    CHECK(fm.values(k, 9) == Approx(ref[9]).epsilon(1e-8));
  }
}

TEST_CASE("extract: matches numpy/scipy reference values", "[features][reference]") {
  const auto& ref = phm_test::features_reference().at("features");
  const Vector sig = phm_test::to_vector(ref.at("signal"));
  const Matrix expected = phm_test::to_matrix(ref.at("values"));
  const Index length = ref.at("length").get<Index>();
  const FeatureMatrix fm = extract(sig, {.length = length, .hop = length}, shape_set());
  REQUIRE(fm.names == ref.at("names").get<std::vector<std::string>>());
  REQUIRE(fm.rows() == expected.rows());
  // Different summation orders (numpy pairwise vs Eigen packets): agreement to ~1e-13.
  CHECK(phm_test::max_rel_error(fm.values, expected) < 1e-12);
  // Spectral features against numpy.fft.rfft (FFT vs direct DFT rounding: ~1e-13 relative).
  const FeatureMatrix sp = extract(sig, {.length = length, .hop = length}, FeatureSet::extended(1000.0));
  CHECK(phm_test::max_rel_error(sp.values.rightCols(6), phm_test::to_matrix(ref.at("spectral"))) < 1e-11);
}

TEST_CASE("extract: spectral features equal a naive DFT and sum to the variance", "[features][property]") {
  const Vector x = random_signal(3 * 128 + 40, 5);
  FeatureSet set = FeatureSet::extended(1000.0);
  const FeatureMatrix fm = extract(x, {.length = 128, .hop = 128, .remainder = Remainder::keep}, set);
  REQUIRE(fm.rows() == 4);
  for (Index k = 0; k < fm.rows(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Index len = fm.lengths[ku];
    const Vector w = x.segment(fm.starts[ku], len);
    const double mu = w.mean();
    // Naive one-sided power spectrum, straight from the definition.
    std::vector<double> band(5, 0.0);
    double total = 0.0, moment = 0.0;
    for (Index b = 0; b <= len / 2; ++b) {
      long double re = 0, im = 0;
      for (Index i = 0; i < len; ++i) {
        const long double ph = 2.0L * std::numbers::pi_v<long double> * static_cast<long double>(b * i) / len;
        re += (w[i] - mu) * std::cos(ph);
        im -= (w[i] - mu) * std::sin(ph);
      }
      const double c = (b == 0 || 2 * b == len) ? 1.0 : 2.0;
      const double p = c * static_cast<double>(re * re + im * im) / static_cast<double>(len * len);
      const double f = static_cast<double>(b) * 1000.0 / static_cast<double>(len);
      total += p;
      moment += f * p;
      for (std::size_t j = 0; j < 5; ++j)
        if (f >= set.band_edges[j] && (f < set.band_edges[j + 1] || (j == 4 && f == set.band_edges[j + 1]))) band[j] += p;
    }
    CHECK(fm.values(k, 13) == Approx(moment / total).epsilon(1e-11));
    for (std::size_t j = 0; j < 5; ++j)
      CHECK_THAT(fm.values(k, 14 + static_cast<Index>(j)), IsClose(band[j], {.abs = 1e-15, .rel = 1e-11}));
    // Parseval: the bands cover 0..fs/2, so they add up to the variance.
    CHECK(fm.values.row(k).tail(5).sum() == Approx(fm.values(k, 3)).epsilon(1e-12));
  }
}

TEST_CASE("extract: window k's row equals window_features of that segment", "[features][unit]") {
  const Vector x = random_signal(1000, 3);
  const FeatureMatrix fm = extract(x, {.length = 100, .hop = 50});
  REQUIRE(fm.rows() == 19);
  CHECK(fm.starts[3] == 150);
  // Same code path on the same samples: bit-identical.
  CHECK((fm.values.row(3).transpose() - window_features(x.segment(150, 100))).cwiseAbs().maxCoeff() == 0.0);
  CHECK(fm.column("crest_factor")[3] == fm.values(3, 7));
  CHECK_THROWS_WITH(fm.index_of("kurtosis"), Catch::Contains("no feature named 'kurtosis'"));
}

TEST_CASE("extract: bad input is rejected with the function, argument and values", "[features][unit]") {
  CHECK_THROWS_WITH(extract(Vector()), Catch::Contains("phm::features::extract") && Catch::Contains("empty"));
  Vector x = Vector::Ones(500);
  x[321] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(extract(x), Catch::Contains("non-finite") && Catch::Contains("321"));
  CHECK_THROWS_WITH(extract(Vector::Ones(99)), Catch::Contains("99 samples") && Catch::Contains("no full window"));
  CHECK_THROWS_WITH(extract(Vector::Ones(500), {.length = 100, .hop = 0}), Catch::Contains("hop must be positive"));
  FeatureSet bad;
  bad.spectral = true;
  bad.band_edges = {0.0, 50.0, 50.0};
  CHECK_THROWS_WITH(extract(Vector::Ones(500), {}, bad), Catch::Contains("band_edges must increase"));
  bad.band_edges = {0.0, 50.0};
  bad.sampling_rate = -1.0;
  CHECK_THROWS_WITH(extract(Vector::Ones(500), {}, bad), Catch::Contains("sampling_rate"));
  CHECK_THROWS_AS(window_features(Vector()), phm::invalid_argument);
}
