// User-defined extensions of phm, in user code, without editing phm: a mother wavelet (the
// log-Gabor), a windowed feature (zero-crossing rate) and a health indicator (mean distance to
// the k nearest healthy windows), each satisfying the library's concept and used through the
// library's normal entry points (CwtOptions::wavelet and Cwt, features::extract_features,
// health::make_indicator / register_indicator / indicator_from_json / HealthReference).
//
//   user_extensions        prints one line per check and exits non-zero if any fails
//
// The data are synthetic so that the program runs in a fraction of a second: six operating
// "modes" of a 1 kHz vibration, a 40 Hz carrier plus a fault component at 10 Hz whose amplitude
// grows with the mode (0, 0, 0.1, 0.2, 0.4, 0.8), plus Gaussian noise σ = 0.05 (seed 42).
#include <phm/core.hpp>
#include <phm/cwt.hpp>
#include <phm/features.hpp>
#include <phm/health.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace {

using phm::Index;
using phm::Matrix;
using phm::Vector;

// ---- 1. A wavelet: the log-Gabor (Field 1987), analytic, Gaussian on a log-frequency axis ----
//   ψ̂(u) = exp(−ln²(u/u0) / (2σ²)) H(u), peak u0, bandwidth σ (in natural-log units).
// L2 constant: ∫ ψ̂² du = u0 σ √π e^{σ²/4} (substitute x = ln(u/u0)). The ridge of an L2
// scalogram is the argmax of √u ψ̂(u): u* = u0 e^{σ²/2}, so λ = 2π/u*. Near the peak ψ̂ is a
// Gaussian of width σ·u0 in u, so the cone-of-influence e-folding time is √2/(σ u0) per scale (the
// same approximation the library uses for the Morse family).
struct LogGabor {
  double u0 = 6.0;
  double sigma = 0.3;

  [[nodiscard]] std::string name() const { return "log-gabor"; }
  [[nodiscard]] bool analytic() const { return true; }
  [[nodiscard]] double log_relative(double u) const {
    const double x = std::log(u / u0);
    return -x * x / (2.0 * sigma * sigma);
  }
  [[nodiscard]] double relative_magnitude(double u) const { return u > 0.0 ? std::exp(log_relative(u)) : 0.0; }
  [[nodiscard]] std::complex<double> fourier(double u, phm::cwt::Normalization norm) const {
    const double l2 = 1.0 / std::sqrt(u0 * sigma * std::sqrt(std::numbers::pi) * std::exp(sigma * sigma / 4.0));
    return {(norm == phm::cwt::Normalization::l2 ? l2 : 2.0) * relative_magnitude(u), 0.0};
  }
  [[nodiscard]] double peak_frequency() const { return u0; }
  [[nodiscard]] double fourier_factor() const { return 2.0 * std::numbers::pi / (u0 * std::exp(sigma * sigma / 2.0)); }
  [[nodiscard]] double coi_factor() const { return std::numbers::sqrt2 / (sigma * u0); }
  [[nodiscard]] phm::cwt::WaveletBand band(double tolerance) const {
    return phm::cwt::unimodal_band([this](double u) { return log_relative(u); }, u0, tolerance);
  }
};
static_assert(phm::cwt::MotherWavelet<LogGabor>);

// ---- 2. A feature: the zero-crossing rate of the mean-removed window (crossings per sample) ----
struct ZeroCrossingRate {
  [[nodiscard]] std::vector<std::string> names() const { return {"zero_crossing_rate"}; }
  [[nodiscard]] Vector compute(const Eigen::Ref<const Vector>& window) const {
    const double mean = window.mean();
    Index crossings = 0;
    for (Index i = 1; i < window.size(); ++i)
      if ((window[i - 1] - mean) * (window[i] - mean) < 0.0) ++crossings;
    return Vector::Constant(1, static_cast<double>(crossings) / static_cast<double>(window.size()));
  }
};
static_assert(phm::features::WindowFeature<ZeroCrossingRate>);

// ---- 3. An indicator: mean Euclidean distance of the z-scored row to its k nearest healthy rows ----
class KnnDistance {
 public:
  KnnDistance(Matrix reference, phm::features::Standardizer scaler, Index k)
      : reference_(std::move(reference)), scaler_(std::move(scaler)), k_(k) {}

  [[nodiscard]] static KnnDistance fit(const Eigen::Ref<const Matrix>& healthy) {
    auto scaler = phm::features::Standardizer::fit(healthy);
    return {scaler.transform(healthy), std::move(scaler), 5};
  }
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X) const {
    const Matrix Z = scaler_.transform(X);
    Vector hi(Z.rows());
    std::vector<double> d(static_cast<std::size_t>(reference_.rows()));
    for (Index i = 0; i < Z.rows(); ++i) {
      for (Index j = 0; j < reference_.rows(); ++j)
        d[static_cast<std::size_t>(j)] = (reference_.row(j) - Z.row(i)).norm();
      std::partial_sort(d.begin(), d.begin() + k_, d.end());
      double sum = 0.0;
      for (Index j = 0; j < k_; ++j) sum += d[static_cast<std::size_t>(j)];
      hi[i] = sum / static_cast<double>(k_);
    }
    return hi;
  }
  [[nodiscard]] Index n_features() const { return reference_.cols(); }
  [[nodiscard]] std::string_view name() const { return "knn_distance"; }
  [[nodiscard]] nlohmann::json to_json() const {
    nlohmann::json rows = nlohmann::json::array();
    for (Index i = 0; i < reference_.rows(); ++i) {
      const Vector r = reference_.row(i).transpose();
      rows.push_back(std::vector<double>(r.data(), r.data() + r.size()));
    }
    return {{"format", "user.knn_distance"}, {"k", k_}, {"standardizer", scaler_.to_json()}, {"reference", rows}};
  }
  [[nodiscard]] static KnnDistance from_json(const nlohmann::json& doc) {
    const auto rows = doc.at("reference").get<std::vector<std::vector<double>>>();
    Matrix ref(static_cast<Index>(rows.size()), static_cast<Index>(rows.at(0).size()));
    for (Index i = 0; i < ref.rows(); ++i)
      for (Index j = 0; j < ref.cols(); ++j) ref(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    return {ref, phm::features::Standardizer::from_json(doc.at("standardizer")), doc.at("k").get<Index>()};
  }

 private:
  Matrix reference_;  // z-scored healthy rows
  phm::features::Standardizer scaler_;
  Index k_;
};
static_assert(phm::health::IndicatorModel<KnnDistance>);

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s  %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

Vector mode_signal(double fault, Index n, phm::Rng& rng) {
  Vector x(n);
  for (Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    x[i] = std::sin(2 * std::numbers::pi * 40 * t) + fault * std::sin(2 * std::numbers::pi * 10 * t) +
           0.05 * phm::standard_normal(rng);
  }
  return x;
}

}  // namespace

int main() {
  const std::vector<double> severity{0.0, 0.0, 0.1, 0.2, 0.4, 0.8};
  phm::Rng rng(42);

  // Features: the library's eight next to the user's, through the generic entry point.
  Matrix rows(0, 9);
  std::vector<int> modes;
  for (std::size_t m = 0; m < severity.size(); ++m) {
    const Vector x = mode_signal(severity[m], 4000, rng);
    const auto fm = phm::features::extract_features(x, {.length = 100, .hop = 100},
                                                    phm::features::TimeDomainFeatures{}, ZeroCrossingRate{});
    rows.conservativeResize(rows.rows() + fm.rows(), fm.cols());
    rows.bottomRows(fm.rows()) = fm.values;
    modes.insert(modes.end(), static_cast<std::size_t>(fm.rows()), static_cast<int>(m));
    if (m == 0) check(fm.names.back() == "zero_crossing_rate" && fm.cols() == 9, "feature: 9 named columns");
  }
  // The 10 Hz fault lowers the crossing rate from 2·40 Hz / 1 kHz = 0.08 per sample.
  const Vector zcr = rows.col(8);
  check(std::abs(zcr.head(40).mean() - 0.08) < 0.01, "feature: zero-crossing rate 0.08 of the 40 Hz carrier");

  // Indicator: fitted on the healthy modes 0 and 1, used through the HealthIndicator interface.
  const Matrix healthy = rows.topRows(80);
  phm::health::register_indicator<KnnDistance>("user.knn_distance");
  const auto fitted = phm::health::make_indicator(KnnDistance::fit(healthy));
  const auto reloaded = phm::health::indicator_from_json(nlohmann::json::parse(fitted->to_json().dump()));
  const Vector hi = reloaded->evaluate(rows);
  check(hi == fitted->evaluate(rows), "indicator: reloaded from its JSON file, same numbers");
  const auto medians = phm::health::mode_medians(hi, modes);
  bool increasing = true;
  for (int m = 2; m < 6; ++m) increasing = increasing && medians.at(m) > medians.at(m - 1);
  check(increasing, "indicator: median HI grows with the fault severity (Eq. 4)");
  const auto reference = phm::health::HealthReference::from_healthy(hi.head(80));
  const double rul_worst = reference.normalized_rul(medians.at(5));
  std::printf("      median HI per mode:");
  for (const auto& [m, v] : medians) std::printf(" M%d %.3f", m, v);
  std::printf("; Normalized-RUL of the worst mode %.3f\n", rul_worst);
  check(rul_worst < 0.5, "indicator: Normalized-RUL (Eq. 5) of the worst mode below 0.5");

  // Wavelet: the library's transform with the user's log-Gabor.
  phm::cwt::CwtOptions options;
  options.wavelet = LogGabor{};
  const Vector tone = mode_signal(0.0, 2000, rng);
  const auto cwt = phm::cwt::Cwt<double>::from_frequency_range(tone.size(), 10.0, 200.0, 16.0, options);
  const Matrix magnitude = cwt.magnitude(tone);
  Index best = 0;
  magnitude.row(1000).maxCoeff(&best);
  const double f_peak = cwt.frequencies()[best];
  std::printf("      log-Gabor scalogram at t = 1 s: peak %.3f at %.2f Hz\n", magnitude(1000, best), f_peak);
  check(std::abs(std::log2(f_peak / 40.0)) <= 1.0 / 32.0, "wavelet: ridge at the 40 Hz tone (within half a voice)");
  check(std::abs(magnitude(1000, best) - 1.0) < 0.05, "wavelet: L1 amplitude of the unit tone is 1 (within 5 %)");
  check(options.wavelet.family() == phm::cwt::WaveletFamily::custom && options.wavelet.name() == "log-gabor",
        "wavelet: held by CwtOptions as a custom family");

  std::printf("%s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
