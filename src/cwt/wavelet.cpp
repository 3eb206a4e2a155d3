// Closed-form frequency-domain wavelets (Torrence & Compo 1998 Table 1; Lilly & Olhede 2009).
#include <phm/cwt/wavelet.hpp>

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace phm::cwt {
namespace {

constexpr const char* kWhere = "phm::cwt::Wavelet";

double parse_number(std::string_view text, std::string_view whole) {
  double value = 0.0;
  const auto* first = text.data();
  const auto* last = text.data() + text.size();
  const auto result = std::from_chars(first, last, value);
  PHM_CHECK(result.ec == std::errc() && result.ptr == last && !text.empty(), "phm::cwt::Wavelet::parse",
            "bad parameter '", text, "' in wavelet '", whole, "'");
  return value;
}

int integer_order(double value, const char* what) {
  PHM_CHECK(std::isfinite(value) && value >= 1.0 && value <= 64.0 && std::floor(value) == value, kWhere, what,
            " order m must be an integer in [1, 64], got ", value);
  return static_cast<int>(value);
}

}  // namespace

WaveletBand unimodal_band(const std::function<double(double)>& log_relative, double peak, double tolerance) {
  PHM_CHECK(tolerance > 0.0 && tolerance < 1.0, "phm::cwt::Wavelet::band", "tolerance must be in (0, 1), got ",
            tolerance);
  const double target = std::log(tolerance);
  // log_relative is unimodal on u > 0 with maximum 0 at the peak: bisect each side.
  const auto bisect = [&](double below, double above) {  // f(below) >= target > f(above) or reverse
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (below + above);
      if (log_relative(mid) >= target) below = mid;
      else above = mid;
    }
    return 0.5 * (below + above);
  };
  double lo = 0.0;
  const double tiny = peak * 1e-12;
  if (log_relative(tiny) < target) lo = bisect(peak, tiny);
  double hi = 2.0 * peak + 1.0;
  while (log_relative(hi) >= target) hi *= 2.0;
  hi = bisect(peak, hi);
  return {lo, hi};
}

namespace {

// |ψ̂(u)|/max|ψ̂| of an analytic wavelet from its log form (zero for u <= 0).
template <class W>
double analytic_relative(const W& w, double u) {
  if (!(u > 0.0)) return 0.0;
  return std::exp(w.log_relative(u));
}

template <class W>
WaveletBand band_of(const W& w, double tolerance) {
  return unimodal_band([&w](double u) { return w.log_relative(u); }, w.peak_frequency(), tolerance);
}

}  // namespace

// ---- Morlet -------------------------------------------------------------------------------

Morlet::Morlet(double omega0) : omega0_(omega0) {
  PHM_CHECK(std::isfinite(omega0) && omega0 > 0.0, kWhere, "::morlet: omega0 must be finite and > 0, got ", omega0);
}
std::string Morlet::name() const { return "morlet:" + ::phm::detail::concat(omega0_); }
double Morlet::relative_magnitude(double u) const { return analytic_relative(*this, u); }
std::complex<double> Morlet::fourier(double u, Normalization norm) const {
  const double scale = norm == Normalization::l2 ? std::pow(std::numbers::pi, -0.25) : 2.0;
  return {scale * relative_magnitude(u), 0.0};
}
double Morlet::fourier_factor() const {
  return 2.0 * (2.0 * std::numbers::pi) / (omega0_ + std::sqrt(2.0 + omega0_ * omega0_));
}
double Morlet::coi_factor() const { return std::numbers::sqrt2; }
WaveletBand Morlet::band(double tolerance) const { return band_of(*this, tolerance); }

// ---- Morse --------------------------------------------------------------------------------

Morse::Morse(double gamma, double beta) : gamma_(gamma), beta_(beta) {
  PHM_CHECK(std::isfinite(gamma) && gamma > 0.0, kWhere, "::morse: gamma must be finite and > 0, got ", gamma);
  PHM_CHECK(std::isfinite(beta) && beta > 0.0, kWhere, "::morse: beta must be finite and > 0, got ", beta);
  peak_ = std::pow(beta / gamma, 1.0 / gamma);
  const double r = (2.0 * beta + 1.0) / gamma;
  // a² = γ 2^r / Γ(r) makes ∫_0^∞ a² u^{2β} e^{-2u^γ} du = 1.
  const double log_a = 0.5 * (std::log(gamma) + r * std::numbers::ln2 - std::lgamma(r));
  l2_peak_ = std::exp(log_a + beta * std::log(peak_) - beta / gamma);
}
std::string Morse::name() const { return "morse:" + ::phm::detail::concat(gamma_, ",", beta_); }
double Morse::log_relative(double u) const { return beta_ * std::log(u / peak_) - (std::pow(u, gamma_) - beta_ / gamma_); }
double Morse::relative_magnitude(double u) const { return analytic_relative(*this, u); }
std::complex<double> Morse::fourier(double u, Normalization norm) const {
  const double scale = norm == Normalization::l2 ? l2_peak_ : 2.0;
  return {scale * relative_magnitude(u), 0.0};
}
double Morse::fourier_factor() const { return 2.0 * std::numbers::pi / std::pow((beta_ + 0.5) / gamma_, 1.0 / gamma_); }
double Morse::coi_factor() const { return std::numbers::sqrt2 * std::sqrt(gamma_ * beta_) / peak_; }
WaveletBand Morse::band(double tolerance) const { return band_of(*this, tolerance); }

// ---- Paul ---------------------------------------------------------------------------------

Paul::Paul(int m) : m_(static_cast<double>(integer_order(m, "::paul:"))) {
  l2_peak_ = std::exp(m_ * std::numbers::ln2 - 0.5 * (std::log(m_) + std::lgamma(2.0 * m_)) + m_ * std::log(m_) - m_);
}
std::string Paul::name() const { return "paul:" + ::phm::detail::concat(m_); }
double Paul::relative_magnitude(double u) const { return analytic_relative(*this, u); }
std::complex<double> Paul::fourier(double u, Normalization norm) const {
  const double scale = norm == Normalization::l2 ? l2_peak_ : 2.0;
  return {scale * relative_magnitude(u), 0.0};
}
double Paul::fourier_factor() const { return 2.0 * (2.0 * std::numbers::pi) / (2.0 * m_ + 1.0); }
double Paul::coi_factor() const { return 1.0 / std::numbers::sqrt2; }
WaveletBand Paul::band(double tolerance) const { return band_of(*this, tolerance); }

// ---- DOG ----------------------------------------------------------------------------------

Dog::Dog(int m) : m_(static_cast<double>(integer_order(m, "::dog:"))) {
  peak_ = std::sqrt(m_);
  l2_peak_ = std::exp(-0.5 * std::lgamma(m_ + 0.5) + 0.5 * m_ * std::log(m_) - 0.5 * m_);
}
std::string Dog::name() const { return "dog:" + ::phm::detail::concat(m_); }
double Dog::relative_magnitude(double u) const {
  u = std::abs(u);
  if (u == 0.0) return 0.0;
  return std::exp(log_relative(u));
}
std::complex<double> Dog::fourier(double u, Normalization norm) const {
  const double scale = norm == Normalization::l2 ? l2_peak_ : 1.0;
  const double magnitude = scale * relative_magnitude(u);
  // −i^m · u^m e^{-u²/2}; u^m carries sign(u)^m.
  const int m = static_cast<int>(m_);
  const double sign = (u < 0.0 && (m % 2 == 1)) ? -1.0 : 1.0;
  static constexpr std::complex<double> i_pow[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  return -i_pow[m % 4] * (sign * magnitude);
}
double Dog::fourier_factor() const { return 2.0 * std::numbers::pi / std::sqrt(m_ + 0.5); }
double Dog::coi_factor() const { return std::numbers::sqrt2; }
WaveletBand Dog::band(double tolerance) const { return band_of(*this, tolerance); }

Wavelet::Wavelet() : Wavelet(Morlet()) {}

// ---- parsing ------------------------------------------------------------------------------

Wavelet Wavelet::parse(std::string_view text) {
  const auto colon = text.find(':');
  const std::string_view family = text.substr(0, colon);
  std::vector<double> params;
  if (colon != std::string_view::npos) {
    std::string_view rest = text.substr(colon + 1);
    while (true) {
      const auto comma = rest.find(',');
      params.push_back(parse_number(rest.substr(0, comma), text));
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  const auto need = [&](std::size_t most) {
    PHM_CHECK(params.size() <= most, "phm::cwt::Wavelet::parse", "wavelet '", text, "' takes at most ", most,
              " parameter(s), got ", params.size());
  };
  const auto order = [&](double fallback) {
    const double v = params.empty() ? fallback : params[0];
    return integer_order(v, "::parse:");
  };
  if (family == "morlet" || family == "amor") {
    need(1);
    return morlet(params.empty() ? 6.0 : params[0]);
  }
  if (family == "morse") {
    PHM_CHECK(params.empty() || params.size() == 2, "phm::cwt::Wavelet::parse", "wavelet '", text,
              "' needs two parameters gamma,beta (e.g. morse:3,20)");
    return params.empty() ? morse() : morse(params[0], params[1]);
  }
  if (family == "paul") {
    need(1);
    return paul(order(4.0));
  }
  if (family == "dog") {
    need(1);
    return dog(order(2.0));
  }
  if (family == "mexh" || family == "mexican_hat") {
    need(0);
    return mexican_hat();
  }
  ::phm::detail::raise<invalid_argument>("phm::cwt::Wavelet::parse: unknown wavelet '", text,
                                  "' (known: morlet[:w0], morse[:gamma,beta], paul[:m], dog[:m], mexh)");
}

double frequency_to_scale(const Wavelet& wavelet, double frequency) {
  PHM_CHECK(std::isfinite(frequency) && frequency > 0.0, "phm::cwt::frequency_to_scale",
            "frequency must be finite and > 0 Hz, got ", frequency);
  return wavelet.peak_frequency() / (2.0 * std::numbers::pi * frequency);
}

double scale_to_frequency(const Wavelet& wavelet, double scale) {
  PHM_CHECK(std::isfinite(scale) && scale > 0.0, "phm::cwt::scale_to_frequency", "scale must be finite and > 0 s, got ",
            scale);
  return wavelet.peak_frequency() / (2.0 * std::numbers::pi * scale);
}

}  // namespace phm::cwt
