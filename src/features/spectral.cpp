// FFT transforms of fixed-length windows with reused FFTW plans (phm/features/spectral.hpp).
#include <phm/features/spectral.hpp>

#include "../cwt/fftw.hpp"

#include <cmath>
#include <mutex>

namespace phm::features {

namespace {
using cwt::detail::AlignedArray;
using cwt::detail::fftw_planner_mutex;
}  // namespace

/// The buffers and plans of one window length: r2c on `input` -> `half`, and the backward
/// complex transform `full` -> `analytic` that turns the one-sided spectrum into z = x + iH[x].
struct SpectrumAnalyzer::Impl {
  Index length;
  Index bins;
  double fs;
  AlignedArray<double, double> input;
  AlignedArray<fftw_complex, double> half;
  AlignedArray<fftw_complex, double> full;
  AlignedArray<fftw_complex, double> analytic;
  std::vector<double> weight;  ///< c_k / L² (Parseval weights of the one-sided spectrum)
  fftw_plan forward = nullptr;
  fftw_plan backward = nullptr;

  Impl(Index n, double rate)
      : length(n), bins(n / 2 + 1), fs(rate), input(static_cast<std::size_t>(n)), half(static_cast<std::size_t>(n / 2 + 1)),
        full(static_cast<std::size_t>(n)), analytic(static_cast<std::size_t>(n)), weight(static_cast<std::size_t>(n / 2 + 1)) {
    const double l2 = static_cast<double>(n) * static_cast<double>(n);
    for (Index k = 0; k < bins; ++k)
      weight[static_cast<std::size_t>(k)] = ((k == 0 || 2 * k == n) ? 1.0 : 2.0) / l2;
    const int len = static_cast<int>(n);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());  // the planner is not thread-safe
    forward = fftw_plan_dft_r2c_1d(len, input.data(), half.data(), FFTW_ESTIMATE);
    backward = fftw_plan_dft_1d(len, full.data(), analytic.data(), FFTW_BACKWARD, FFTW_ESTIMATE);
    if (forward == nullptr || backward == nullptr) {
      if (forward != nullptr) fftw_destroy_plan(forward);
      if (backward != nullptr) fftw_destroy_plan(backward);
      throw runtime_error("phm::features::SpectrumAnalyzer: FFTW could not plan transforms of length " +
                          std::to_string(n));
    }
  }
  ~Impl() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(forward);
    fftw_destroy_plan(backward);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  /// power[k] = c_k |half[k]|² / L².
  void power_of_half(double* power) const {
    for (Index k = 0; k < bins; ++k) {
      const auto u = static_cast<std::size_t>(k);
      power[k] = weight[u] * (half[u][0] * half[u][0] + half[u][1] * half[u][1]);
    }
  }
  /// analytic = L · (x + iH[x]) for the x whose transform is in `half` (Marple 1999: X_k h_k).
  void analytic_from_half() {
    const auto n = static_cast<std::size_t>(length);
    const std::size_t positive = (n + 1) / 2;  // bins 1..positive-1 are doubled
    full[0][0] = half[0][0];
    full[0][1] = half[0][1];
    for (std::size_t k = 1; k < positive; ++k) {
      full[k][0] = 2.0 * half[k][0];
      full[k][1] = 2.0 * half[k][1];
    }
    std::size_t k = positive;
    if (n % 2 == 0) {  // Nyquist bin, weight 1
      full[k][0] = half[k][0];
      full[k][1] = half[k][1];
      ++k;
    }
    for (; k < n; ++k) full[k][0] = full[k][1] = 0.0;
    fftw_execute(backward);
  }
};

SpectrumAnalyzer::SpectrumAnalyzer(Index length, double sampling_rate) {
  constexpr const char* where = "phm::features::SpectrumAnalyzer";
  PHM_CHECK(length >= 2, where, "length must be >= 2 samples, got ", length);
  PHM_CHECK(std::isfinite(sampling_rate) && sampling_rate > 0.0, where,
            "sampling_rate must be positive and finite, got ", sampling_rate);
  impl_ = std::make_unique<Impl>(length, sampling_rate);
}
SpectrumAnalyzer::~SpectrumAnalyzer() = default;
SpectrumAnalyzer::SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept = default;
SpectrumAnalyzer& SpectrumAnalyzer::operator=(SpectrumAnalyzer&&) noexcept = default;

Index SpectrumAnalyzer::length() const noexcept { return impl_->length; }
Index SpectrumAnalyzer::bins() const noexcept { return impl_->bins; }
double SpectrumAnalyzer::sampling_rate() const noexcept { return impl_->fs; }
double SpectrumAnalyzer::frequency(Index k) const noexcept {
  return static_cast<double>(k) * impl_->fs / static_cast<double>(impl_->length);
}

void SpectrumAnalyzer::spectra(const double* x, double mean, double* power, double* envelope_power,
                               double* envelope_rms) {
  Impl& m = *impl_;
  const auto n = static_cast<std::size_t>(m.length);
  for (std::size_t i = 0; i < n; ++i) m.input[i] = x[i] - mean;
  fftw_execute(m.forward);
  m.power_of_half(power);
  if (envelope_power == nullptr) return;
  m.analytic_from_half();
  // |z| = |analytic| / L; the envelope's mean is removed before its spectrum.
  const double scale = 1.0 / static_cast<double>(m.length);
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double re = m.analytic[i][0], im = m.analytic[i][1];
    const double e2 = (re * re + im * im) * scale * scale;
    sum_sq += e2;
    const double e = std::sqrt(e2);
    m.input[i] = e;
    sum += e;
  }
  if (envelope_rms != nullptr) *envelope_rms = std::sqrt(sum_sq / static_cast<double>(n));
  const double envelope_mean = sum / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) m.input[i] -= envelope_mean;
  fftw_execute(m.forward);
  m.power_of_half(envelope_power);
}

Vector SpectrumAnalyzer::power_spectrum(const Eigen::Ref<const Vector>& x) {
  PHM_CHECK(x.size() == length(), "phm::features::SpectrumAnalyzer::power_spectrum", "the window has ", x.size(),
            " samples, the analyser ", length());
  const Vector contiguous = x;
  Vector p(bins());
  spectra(contiguous.data(), contiguous.mean(), p.data(), nullptr, nullptr);
  return p;
}

Eigen::VectorXcd SpectrumAnalyzer::analytic_signal(const Eigen::Ref<const Vector>& x) {
  PHM_CHECK(x.size() == length(), "phm::features::SpectrumAnalyzer::analytic_signal", "the window has ", x.size(),
            " samples, the analyser ", length());
  Impl& m = *impl_;
  for (Index i = 0; i < m.length; ++i) m.input[static_cast<std::size_t>(i)] = x[i];
  fftw_execute(m.forward);
  m.analytic_from_half();
  Eigen::VectorXcd z(m.length);
  const double scale = 1.0 / static_cast<double>(m.length);
  for (Index i = 0; i < m.length; ++i) {
    const auto u = static_cast<std::size_t>(i);
    z[i] = {m.analytic[u][0] * scale, m.analytic[u][1] * scale};
  }
  return z;
}

Vector SpectrumAnalyzer::envelope(const Eigen::Ref<const Vector>& x) { return analytic_signal(x).cwiseAbs(); }

Vector SpectrumAnalyzer::envelope_spectrum(const Eigen::Ref<const Vector>& x) {
  PHM_CHECK(x.size() == length(), "phm::features::SpectrumAnalyzer::envelope_spectrum", "the window has ", x.size(),
            " samples, the analyser ", length());
  const Vector contiguous = x;
  Vector p(bins()), e(bins());
  spectra(contiguous.data(), contiguous.mean(), p.data(), e.data(), nullptr);
  return e;
}

}  // namespace phm::features
