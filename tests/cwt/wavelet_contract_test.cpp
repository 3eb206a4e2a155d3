// The MotherWavelet contract, one templated suite run over every implementation: the four
// built-ins, the type-erased Wavelet, and a user-defined type written here as a user would.
#include <catch2/catch.hpp>

#include <phm/cwt.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

namespace {

namespace cwt = phm::cwt;
using cwt::Normalization;

// A user-defined analytic wavelet outside the library: the Morlet written from its formula
// ψ̂0(u) = π^{-1/4} e^{-(u-ω0)²/2} H(u) with ω0 = 6, so the transform it drives can be compared
// with the built-in bit for bit.
struct UserMorlet {
  double omega0 = 6.0;
  [[nodiscard]] std::string name() const { return "user-morlet"; }
  [[nodiscard]] bool analytic() const { return true; }
  [[nodiscard]] double log_relative(double u) const { return -0.5 * (u - omega0) * (u - omega0); }
  [[nodiscard]] double relative_magnitude(double u) const { return u > 0.0 ? std::exp(log_relative(u)) : 0.0; }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm) const {
    return {(norm == Normalization::l2 ? std::pow(std::numbers::pi, -0.25) : 2.0) * relative_magnitude(u), 0.0};
  }
  [[nodiscard]] double peak_frequency() const { return omega0; }
  [[nodiscard]] double fourier_factor() const {
    return 2.0 * (2.0 * std::numbers::pi) / (omega0 + std::sqrt(2.0 + omega0 * omega0));
  }
  [[nodiscard]] double coi_factor() const { return std::numbers::sqrt2; }
  [[nodiscard]] cwt::WaveletBand band(double tolerance) const {
    return cwt::unimodal_band([this](double u) { return log_relative(u); }, omega0, tolerance);
  }
};

static_assert(cwt::MotherWavelet<cwt::Morlet> && cwt::MotherWavelet<cwt::Morse> && cwt::MotherWavelet<cwt::Paul> &&
              cwt::MotherWavelet<cwt::Dog> && cwt::MotherWavelet<cwt::Wavelet> && cwt::MotherWavelet<UserMorlet>);
static_assert(!cwt::MotherWavelet<double>);

template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

}  // namespace

TEMPLATE_TEST_CASE("MotherWavelet contract", "[cwt][contract]", cwt::Morlet, cwt::Morse, cwt::Paul, cwt::Dog,
                   cwt::Wavelet, UserMorlet) {
  const TestType w{};
  INFO(w.name());
  const double up = w.peak_frequency();
  REQUIRE(std::isfinite(up));
  REQUIRE(up > 0.0);
  CHECK(!std::string(w.name()).empty());

  SECTION("L1 peak is 2 (analytic) or 1 (real) at peak_frequency, and it is the maximum") {
    const double peak = std::abs(w.fourier(up, Normalization::l1));
    CHECK(std::abs(peak - (w.analytic() ? 2.0 : 1.0)) <= 1e-14);
    CHECK(std::abs(w.fourier(up * 1.001, Normalization::l1)) < peak);
    CHECK(std::abs(w.fourier(up * 0.999, Normalization::l1)) < peak);
  }
  SECTION("relative_magnitude is |fourier| over its peak, in [0, 1]") {
    const double peak = std::abs(w.fourier(up, Normalization::l1));
    for (const double f : {0.05, 0.3, 0.9, 1.0, 1.2, 2.0, 3.5}) {
      const double u = f * up;
      const double r = w.relative_magnitude(u);
      CHECK(r >= 0.0);
      CHECK(r <= 1.0 + 1e-14);  // the closed forms reach 1 at u_p up to rounding (Morse: 1 + 2e-16)
      CHECK(std::abs(r - std::abs(w.fourier(u, Normalization::l1)) / peak) <= 1e-14 * std::max(r, 1e-300));
    }
  }
  SECTION("analytic wavelets vanish for u <= 0; real ones are even in magnitude") {
    if (w.analytic()) {
      CHECK(w.fourier(0.0, Normalization::l1) == std::complex<double>(0.0, 0.0));
      CHECK(w.fourier(-up, Normalization::l2) == std::complex<double>(0.0, 0.0));
    } else {
      CHECK(std::abs(std::abs(w.fourier(-up, Normalization::l1)) - std::abs(w.fourier(up, Normalization::l1))) <= 1e-15);
    }
  }
  SECTION("L2 form has unit energy (TC98 Eq. 8), Simpson to 1e-9") {
    const double hi = w.band(1e-20).hi;
    const double lo = w.analytic() ? 0.0 : -hi;
    const double energy = simpson([&](double u) { return std::norm(w.fourier(u, Normalization::l2)); }, lo, hi, 200000);
    CHECK(std::abs(energy - 1.0) <= 1e-9);
  }
  SECTION("band(tol) brackets |psi| >= tol * peak") {
    for (const double tol : {1e-4, 1e-13}) {
      const cwt::WaveletBand b = w.band(tol);
      CHECK(b.lo < up);
      CHECK(b.hi > up);
      CHECK(std::abs(w.relative_magnitude(b.hi) / tol - 1.0) <= 1e-6);
      CHECK(w.relative_magnitude(b.hi * 1.01) < tol);
    }
  }
  SECTION("Fourier and cone-of-influence factors are positive and finite") {
    CHECK(std::isfinite(w.fourier_factor()));
    CHECK(w.fourier_factor() > 0.0);
    CHECK(std::isfinite(w.coi_factor()));
    CHECK(w.coi_factor() > 0.0);
  }
  SECTION("wrapped in a Wavelet it answers bit for bit the same") {
    const cwt::Wavelet any = w;
    CHECK(any.peak_frequency() == w.peak_frequency());
    CHECK(any.fourier_factor() == w.fourier_factor());
    CHECK(any.coi_factor() == w.coi_factor());
    CHECK(any.analytic() == static_cast<bool>(w.analytic()));
    CHECK(any.name() == std::string(w.name()));
    for (const double f : {0.5, 1.0, 1.7})
      CHECK(any.fourier(f * up, Normalization::l2) == w.fourier(f * up, Normalization::l2));
    CHECK(any.band(1e-8).hi == w.band(1e-8).hi);
  }
}

TEST_CASE("MotherWavelet: a user-defined wavelet drives the compiled transform (bit for bit the built-in)",
          "[cwt][contract]") {
  const phm::Index n = 512;
  phm::Vector x(n);
  for (phm::Index i = 0; i < n; ++i)
    x[i] = std::sin(2.0 * std::numbers::pi * 40.0 * static_cast<double>(i) / 1000.0) + 0.1 * std::cos(0.3 * static_cast<double>(i));
  cwt::CwtOptions builtin;
  builtin.wavelet = cwt::Wavelet::morlet(6.0);
  cwt::CwtOptions user;
  user.wavelet = UserMorlet{};
  CHECK(user.wavelet.family() == cwt::WaveletFamily::custom);
  const auto a = cwt::Cwt<double>::from_frequency_range(n, 5.0, 200.0, 4.0, builtin);
  const auto b = cwt::Cwt<double>::from_frequency_range(n, 5.0, 200.0, 4.0, user);
  REQUIRE(a.scales() == b.scales());
  CHECK(a.transform(x).coefficients == b.transform(x).coefficients);
  CHECK(a.frames(x).values == b.frames(x).values);
}
