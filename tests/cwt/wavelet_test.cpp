// Wavelets and scales: closed forms checked against numerical quadrature and maximization.
#include <catch2/catch.hpp>

#include <phm/cwt.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/tolerance.hpp"

using phm::test::IsClose;

namespace {

using phm::cwt::Normalization;
using phm::cwt::Wavelet;

std::vector<Wavelet> all_wavelets() {
  return {Wavelet::morlet(6.0), Wavelet::morlet(10.0), Wavelet::morse(3.0, 20.0), Wavelet::morse(2.0, 4.0),
          Wavelet::paul(4),     Wavelet::paul(1),      Wavelet::dog(2),           Wavelet::dog(1),
          Wavelet::dog(6)};
}

// ∫ f(u) du over [a, b] by composite Simpson with n (even) panels.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

// argmax of a unimodal g on [a, b] by golden-section search.
template <class G>
double golden_max(G g, double a, double b) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 200; ++it) {
    const double c = b - r * (b - a);
    const double d = a + r * (b - a);
    if (g(c) > g(d)) b = d;
    else a = c;
  }
  return 0.5 * (a + b);
}

}  // namespace

TEST_CASE("Wavelet: L2 form has unit energy, integral |psi0(u)|^2 du = 1 (TC98 Eq. 8)", "[cwt][unit]") {
  for (const auto& w : all_wavelets()) {
    INFO(w.name());
    const double hi = w.band(1e-20).hi;
    const double lo = w.analytic() ? 0.0 : -hi;
    const double energy = simpson([&](double u) { return std::norm(w.fourier(u, Normalization::l2)); }, lo, hi, 200000);
    CHECK(energy == Approx(1.0).epsilon(1e-9));  // Simpson on a smooth integrand: error far below 1e-9
  }
}

TEST_CASE("Wavelet: L1 form peaks at 2 (analytic) or 1 (real) at peak_frequency", "[cwt][unit]") {
  for (const auto& w : all_wavelets()) {
    INFO(w.name());
    const double up = w.peak_frequency();
    const double peak = std::abs(w.fourier(up, Normalization::l1));
    CHECK(peak == Approx(w.analytic() ? 2.0 : 1.0).epsilon(1e-14));
    // u_p is the maximizer: numerical argmax agrees to 1e-6 (golden section on a flat top).
    const double numeric = golden_max([&](double u) { return std::abs(w.fourier(u)); }, 1e-6, 4.0 * up + 5.0);
    CHECK(numeric == Approx(up).epsilon(1e-6));
    CHECK(w.relative_magnitude(up) == Approx(1.0).epsilon(1e-14));
    if (w.analytic()) {
      CHECK(w.fourier(-up) == std::complex<double>(0.0, 0.0));
      CHECK(w.fourier(0.0) == std::complex<double>(0.0, 0.0));
    } else {
      CHECK(std::abs(w.fourier(-up)) == Approx(peak).epsilon(1e-15));
    }
  }
}

TEST_CASE("Wavelet: Fourier factor is the ridge of the L2 scalogram, 2*pi/argmax sqrt(u)|psi(u)|", "[cwt][unit]") {
  for (const auto& w : all_wavelets()) {
    INFO(w.name());
    const double u = golden_max([&](double v) { return std::sqrt(v) * std::abs(w.fourier(v)); }, 1e-6,
                                4.0 * w.peak_frequency() + 5.0);
    CHECK(w.fourier_factor() == Approx(2.0 * std::numbers::pi / u).epsilon(1e-6));
  }
  // TC98 Table 1 (three decimals printed there).
  CHECK_THAT(Wavelet::morlet(6.0).fourier_factor(), IsClose(1.033, {.abs = 5e-4}));
  CHECK_THAT(Wavelet::paul(4).fourier_factor(), IsClose(1.398, {.abs = 2e-3}));  // 4π/9 = 1.3963
  CHECK_THAT(Wavelet::dog(2).fourier_factor(), IsClose(3.974, {.abs = 5e-4}));
}

TEST_CASE("Wavelet: Morse peak (beta/gamma)^(1/gamma), MATLAB default 1.882 rad", "[cwt][unit]") {
  CHECK(Wavelet::morse().peak_frequency() == Approx(std::cbrt(20.0 / 3.0)).epsilon(1e-15));
  CHECK_THAT(Wavelet::morse().peak_frequency(), IsClose(1.882, {.abs = 5e-4}));
  // A Morse with gamma = 2 is a (one-sided) Gaussian-like family: COI reduces as documented.
  CHECK(Wavelet::morse(3.0, 20.0).coi_factor() == Approx(std::sqrt(2.0 * 60.0) / std::cbrt(20.0 / 3.0)).epsilon(1e-15));
}

TEST_CASE("Wavelet: band() brackets |psi| >= tolerance * peak", "[cwt][unit]") {
  for (const auto& w : all_wavelets()) {
    INFO(w.name());
    for (const double tol : {1e-3, 1e-8, 1e-13}) {
      const auto b = w.band(tol);
      CHECK(w.relative_magnitude(b.hi) == Approx(tol).epsilon(1e-6));
      CHECK(w.relative_magnitude(b.hi * 1.01) < tol);
      if (b.lo > 0.0) {
        CHECK(w.relative_magnitude(b.lo) == Approx(tol).epsilon(1e-6));
        CHECK(w.relative_magnitude(b.lo * 0.99) < tol);
      }
    }
  }
}

TEST_CASE("Wavelet: parse and name round-trip; bad names are rejected", "[cwt][unit]") {
  for (const auto& w : all_wavelets()) {
    const Wavelet back = Wavelet::parse(w.name());
    CHECK(back.family() == w.family());
    CHECK(back.first_parameter() == w.first_parameter());
    CHECK(back.second_parameter() == w.second_parameter());
  }
  CHECK(Wavelet::parse("mexh").family() == phm::cwt::WaveletFamily::dog);
  CHECK(Wavelet::parse("morlet").first_parameter() == 6.0);
  CHECK_THROWS_AS(Wavelet::parse("haar"), phm::invalid_argument);
  CHECK_THROWS_AS(Wavelet::parse("morlet:abc"), phm::invalid_argument);
  CHECK_THROWS_AS(Wavelet::parse("morse:3"), phm::invalid_argument);
  CHECK_THROWS_AS(Wavelet::parse("paul:2.5"), phm::invalid_argument);
  CHECK_THROWS_AS(Wavelet::morlet(-1.0), phm::invalid_argument);
  CHECK_THROWS_AS(Wavelet::dog(0), phm::invalid_argument);
}

TEST_CASE("Scales: scale <-> frequency round trip and the voices-per-octave grid", "[cwt][unit]") {
  const Wavelet w = Wavelet::morlet(6.0);
  for (const double f : {0.01, 2.0, 40.6, 400.0, 1e5}) {
    const double s = phm::cwt::frequency_to_scale(w, f);
    CHECK(phm::cwt::scale_to_frequency(w, s) == Approx(f).epsilon(1e-15));
    CHECK(s == Approx(6.0 / (2.0 * std::numbers::pi * f)).epsilon(1e-15));
  }
  const phm::Vector f = phm::cwt::octave_frequencies(2.0, 400.0, 8.0);
  REQUIRE(f.size() == 62);  // j = 0 … ⌊8·log2(200)⌋ = 61
  CHECK(f[0] == 2.0);
  CHECK(f[61] <= 400.0);
  for (phm::Index j = 1; j < f.size(); ++j) CHECK(f[j] / f[j - 1] == Approx(std::exp2(1.0 / 8.0)).epsilon(1e-14));
  CHECK(phm::cwt::octave_frequencies(2.0, 4.0, 8.0).size() == 9);  // fmax on the grid is kept
  const phm::Vector s = phm::cwt::scales_from_frequency_range(w, 2.0, 400.0, 8.0, 1000.0);
  const phm::Vector back = phm::cwt::frequencies_of(w, s);
  CHECK((back - f).cwiseAbs().maxCoeff() < 1e-12);
  // TC98: s0 = 2 dt, dj = 1/4 over N = 1000 samples at dt = 0.25: J = ⌊log2(250/0.5)·4⌋ = 35.
  CHECK(phm::cwt::tc98_scale_count(1000, 4.0, 0.5, 0.25) == 36);
  const phm::Vector ps = phm::cwt::power_scales(0.5, 0.25, 36);
  CHECK(ps[4] == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("Scales: bad limits are rejected with the values", "[cwt][unit]") {
  const Wavelet w = Wavelet::morlet(6.0);
  CHECK_THROWS_WITH(phm::cwt::scales_from_frequency_range(w, 2.0, 600.0, 8.0, 1000.0),
                    Catch::Contains("above the Nyquist frequency 500"));
  CHECK_THROWS_AS(phm::cwt::octave_frequencies(0.0, 10.0, 8.0), phm::invalid_argument);
  CHECK_THROWS_AS(phm::cwt::octave_frequencies(20.0, 10.0, 8.0), phm::invalid_argument);
  CHECK_THROWS_AS(phm::cwt::octave_frequencies(2.0, 10.0, 0.0), phm::invalid_argument);
  CHECK_THROWS_AS(phm::cwt::octave_frequencies(2.0, std::nan(""), 8.0), phm::invalid_argument);
  CHECK_THROWS_AS(phm::cwt::power_scales(-1.0, 0.25, 4), phm::invalid_argument);
  CHECK_THROWS_AS(phm::cwt::frequency_to_scale(w, 0.0), phm::invalid_argument);
}
