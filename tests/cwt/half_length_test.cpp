// The length-M transforms done on the length-M/2 plan (src/cwt/half_length.hpp): the twiddles, the
// forward real FFT from the half-length complex FFT, and the full-rate inverse split into even and odd
// samples, each against a direct long-double evaluation of its definition.
#include <catch2/catch.hpp>

#include <phm/cwt.hpp>

#include "../../src/cwt/half_length.hpp"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace {

using phm::Index;
using cld = std::complex<long double>;

constexpr long double two_pi = 2.0L * std::numbers::pi_v<long double>;

std::vector<double> random_samples(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (auto& v : x) v = phm::standard_normal(rng);
  return x;
}

/// X_k = Σ_n x_n e^{−2πikn/M} in long double.
cld direct_dft(const std::vector<double>& x, Index k) {
  cld sum = 0.0L;
  const auto m = static_cast<Index>(x.size());
  for (Index i = 0; i < m; ++i) {
    const long double angle = -two_pi * static_cast<long double>((k * i) % m) / static_cast<long double>(m);
    sum += static_cast<long double>(x[static_cast<std::size_t>(i)]) * cld(std::cos(angle), std::sin(angle));
  }
  return sum;
}

/// Eq. 4 of Torrence & Compo (1998) by its definition for a periodic signal (M = N, p = 0), long double:
/// W(n) = (1/M) Σ_k X_k ψ̂*(s ω_k) e^{2πikn/M}, ω_k = 2π f_s k/M for k < M/2, 2π f_s (k − M)/M above, the
/// Nyquist bin (even M) the mean of ψ̂*(±π f_s).
std::vector<cld> direct_transform(const std::vector<double>& x, const phm::cwt::Wavelet& wavelet, double s) {
  const auto m = static_cast<Index>(x.size());
  std::vector<cld> product(static_cast<std::size_t>(m));
  for (Index k = 0; k < m; ++k) {
    const auto psi = [&](Index signed_k) {
      return std::conj(wavelet.fourier(s * 2.0 * std::numbers::pi * static_cast<double>(signed_k) / static_cast<double>(m)));
    };
    std::complex<double> filter = k < m - k ? psi(k) : psi(k - m);
    if (2 * k == m) filter = 0.5 * (psi(k) + psi(-k));
    product[static_cast<std::size_t>(k)] = direct_dft(x, k) * cld(filter.real(), filter.imag());
  }
  std::vector<cld> w(static_cast<std::size_t>(m));
  for (Index i = 0; i < m; ++i) {
    cld sum = 0.0L;
    for (Index k = 0; k < m; ++k) {
      const long double angle = two_pi * static_cast<long double>((k * i) % m) / static_cast<long double>(m);
      sum += product[static_cast<std::size_t>(k)] * cld(std::cos(angle), std::sin(angle));
    }
    w[static_cast<std::size_t>(i)] = sum / static_cast<long double>(m);
  }
  return w;
}

}  // namespace

TEST_CASE("half-length FFTs: twiddles e^{2 pi i k/M} to 2.3e-16 by octant symmetry", "[cwt][unit]") {
  for (const Index m : {32, 48, 1024, 131072}) {
    INFO("M = " << m);
    std::vector<std::complex<double>> w(static_cast<std::size_t>(m / 2));
    phm::cwt::detail::half_length_twiddles(m, w.data());
    long double worst = 0.0L;
    for (Index k = 0; k < m / 2; ++k) {
      const long double angle = two_pi * static_cast<long double>(k) / static_cast<long double>(m);
      const auto v = w[static_cast<std::size_t>(k)];
      worst = std::max(worst, std::abs(cld(v.real(), v.imag()) - cld(std::cos(angle), std::sin(angle))));
    }
    CHECK(static_cast<double>(worst) <= 2.3e-16);
  }
}

TEST_CASE("half-length FFTs: the real FFT from the M/2 complex FFT equals the direct DFT", "[cwt][unit]") {
  for (const Index m : {32, 96, 1024}) {
    INFO("M = " << m);
    const std::vector<double> x = random_samples(m, 11);
    auto* buffer = static_cast<std::complex<double>*>(fftw_malloc(sizeof(std::complex<double>) * static_cast<std::size_t>(m / 2)));
    auto* as_fftw = reinterpret_cast<fftw_complex*>(buffer);
    fftw_plan plan = fftw_plan_dft_1d(static_cast<int>(m / 2), as_fftw, as_fftw, FFTW_BACKWARD, FFTW_ESTIMATE);
    auto* real = reinterpret_cast<double*>(buffer);
    std::copy(x.begin(), x.end(), real);
    phm::cwt::detail::pack_conjugate(real, m);
    fftw_execute(plan);
    std::vector<std::complex<double>> w(static_cast<std::size_t>(m / 2)), spectrum(static_cast<std::size_t>(m / 2 + 1));
    phm::cwt::detail::half_length_twiddles(m, w.data());
    phm::cwt::detail::real_spectrum_from_half(buffer, w.data(), m, spectrum.data());
    fftw_destroy_plan(plan);
    fftw_free(buffer);
    long double worst = 0.0L, largest = 0.0L;
    for (Index k = 0; k <= m / 2; ++k) {
      const cld want = direct_dft(x, k);
      const auto got = spectrum[static_cast<std::size_t>(k)];
      worst = std::max(worst, std::abs(cld(got.real(), got.imag()) - want));
      largest = std::max(largest, std::abs(want));
    }
    CHECK(static_cast<double>(worst / largest) <= 1e-15);
  }
}

TEST_CASE("half-length FFTs: full-rate coefficients on the M/2 plan equal Eq. 4 by its definition",
          "[cwt][reference]") {
  // Periodic padding makes M = N: 96 (a multiple of 16, the M/2 path) and 97 (odd, FFTW's own plans),
  // for the analytic Morlet (a band reaching the Nyquist bin, which is halved) and the real DOG
  // (mirror bins); the coefficients, |W| and the one-sample frames log(1 + |W|) are compared.
  for (const Index n : {96, 97}) {
    for (const auto& wavelet : {phm::cwt::Wavelet::morlet(6.0), phm::cwt::Wavelet::dog(2)}) {
      INFO("N = " << n << ", " << wavelet.name());
      phm::cwt::CwtOptions opt;
      opt.sampling_rate = 1.0;
      opt.wavelet = wavelet;
      opt.padding = phm::cwt::Padding::periodic;
      phm::Vector scales(2);
      scales << wavelet.peak_frequency() / (2.0 * std::numbers::pi * 0.4), 6.0;  // peak at 0.4 f_s (near Nyquist), low
      const phm::cwt::Cwt<double> cwt(n, scales, opt);
      CHECK(phm::cwt::detail::uses_half_length(cwt.fft_length()) == (n % 16 == 0));
      const std::vector<double> samples = random_samples(n, 5);
      const phm::Vector x = Eigen::Map<const phm::Vector>(samples.data(), n);
      const auto coefficients = cwt.transform(x).coefficients;
      const phm::Matrix magnitude = cwt.magnitude(x);
      const auto frames = cwt.frames(x, {1, 1, false}).values;
      for (Index j = 0; j < scales.size(); ++j) {
        const std::vector<cld> want = direct_transform(samples, wavelet, scales[j]);
        long double worst = 0.0L, largest = 0.0L, worst_log = 0.0L;
        for (Index i = 0; i < n; ++i) {
          const cld w = want[static_cast<std::size_t>(i)];
          const auto got = coefficients(i, j);
          worst = std::max(worst, std::abs(cld(got.real(), got.imag()) - w));
          worst = std::max(worst, std::abs(static_cast<long double>(magnitude(i, j)) - std::abs(w)));
          worst_log = std::max(worst_log, std::abs(static_cast<long double>(frames(i, j)) - std::log1p(std::abs(w))));
          largest = std::max(largest, std::abs(w));
        }
        INFO("scale " << scales[j] << ": relative " << static_cast<double>(worst / largest) << ", log "
                      << static_cast<double>(worst_log));
        // The transform skips bins below band_tolerance = 1e-13 of the peak (measured: 2e-14 at the
        // low Morlet scale, 5e-16 elsewhere, on either path).
        CHECK(static_cast<double>(worst / largest) <= 1e-13);
        CHECK(static_cast<double>(worst_log) <= 1e-13);
      }
    }
  }
}
