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

Wavelet::Wavelet(WaveletFamily family, double p1, double p2) : family_(family), p1_(p1), p2_(p2) {
  const double pi = std::numbers::pi;
  switch (family_) {
    case WaveletFamily::morlet:
      peak_ = p1_;
      l2_peak_ = std::pow(pi, -0.25);
      break;
    case WaveletFamily::morse: {
      const double gamma = p1_;
      const double beta = p2_;
      peak_ = std::pow(beta / gamma, 1.0 / gamma);
      const double r = (2.0 * beta + 1.0) / gamma;
      // a² = γ 2^r / Γ(r) makes ∫_0^∞ a² u^{2β} e^{-2u^γ} du = 1.
      const double log_a = 0.5 * (std::log(gamma) + r * std::numbers::ln2 - std::lgamma(r));
      l2_peak_ = std::exp(log_a + beta * std::log(peak_) - beta / gamma);
      break;
    }
    case WaveletFamily::paul: {
      const double m = p1_;
      peak_ = m;
      l2_peak_ = std::exp(m * std::numbers::ln2 - 0.5 * (std::log(m) + std::lgamma(2.0 * m)) + m * std::log(m) - m);
      break;
    }
    case WaveletFamily::dog: {
      const double m = p1_;
      peak_ = std::sqrt(m);
      l2_peak_ = std::exp(-0.5 * std::lgamma(m + 0.5) + 0.5 * m * std::log(m) - 0.5 * m);
      break;
    }
  }
}

Wavelet Wavelet::morlet(double omega0) {
  PHM_CHECK(std::isfinite(omega0) && omega0 > 0.0, kWhere, "::morlet: omega0 must be finite and > 0, got ", omega0);
  return {WaveletFamily::morlet, omega0, 0.0};
}

Wavelet Wavelet::morse(double gamma, double beta) {
  PHM_CHECK(std::isfinite(gamma) && gamma > 0.0, kWhere, "::morse: gamma must be finite and > 0, got ", gamma);
  PHM_CHECK(std::isfinite(beta) && beta > 0.0, kWhere, "::morse: beta must be finite and > 0, got ", beta);
  return {WaveletFamily::morse, gamma, beta};
}

Wavelet Wavelet::paul(int m) { return {WaveletFamily::paul, static_cast<double>(integer_order(m, "::paul:")), 0.0}; }

Wavelet Wavelet::dog(int m) { return {WaveletFamily::dog, static_cast<double>(integer_order(m, "::dog:")), 0.0}; }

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
  detail::raise<invalid_argument>("phm::cwt::Wavelet::parse: unknown wavelet '", text,
                                  "' (known: morlet[:w0], morse[:gamma,beta], paul[:m], dog[:m], mexh)");
}

std::string Wavelet::name() const {
  switch (family_) {
    case WaveletFamily::morlet: return "morlet:" + detail::concat(p1_);
    case WaveletFamily::morse: return "morse:" + detail::concat(p1_, ",", p2_);
    case WaveletFamily::paul: return "paul:" + detail::concat(p1_);
    case WaveletFamily::dog: return "dog:" + detail::concat(p1_);
  }
  return {};
}

double Wavelet::log_relative(double u) const {
  switch (family_) {
    case WaveletFamily::morlet: return -0.5 * (u - p1_) * (u - p1_);
    case WaveletFamily::morse: return p2_ * std::log(u / peak_) - (std::pow(u, p1_) - p2_ / p1_);
    case WaveletFamily::paul: return p1_ * std::log(u / p1_) - (u - p1_);
    case WaveletFamily::dog: return p1_ * std::log(u / peak_) - 0.5 * (u * u - p1_);
  }
  return 0.0;
}

double Wavelet::relative_magnitude(double u) const {
  if (analytic()) {
    if (!(u > 0.0)) return 0.0;
  } else {
    u = std::abs(u);
    if (u == 0.0) return 0.0;
  }
  return std::exp(log_relative(u));
}

std::complex<double> Wavelet::fourier(double u, Normalization norm) const {
  const double scale = norm == Normalization::l2 ? l2_peak_ : (analytic() ? 2.0 : 1.0);
  const double magnitude = scale * relative_magnitude(u);
  if (analytic()) return {magnitude, 0.0};
  // DOG: −i^m · u^m e^{-u²/2}; u^m carries sign(u)^m.
  const int m = static_cast<int>(p1_);
  const double sign = (u < 0.0 && (m % 2 == 1)) ? -1.0 : 1.0;
  static constexpr std::complex<double> i_pow[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  return -i_pow[m % 4] * (sign * magnitude);
}

double Wavelet::peak_frequency() const { return peak_; }

double Wavelet::fourier_factor() const {
  const double two_pi = 2.0 * std::numbers::pi;
  switch (family_) {
    case WaveletFamily::morlet: return 2.0 * two_pi / (p1_ + std::sqrt(2.0 + p1_ * p1_));
    case WaveletFamily::morse: return two_pi / std::pow((p2_ + 0.5) / p1_, 1.0 / p1_);
    case WaveletFamily::paul: return 2.0 * two_pi / (2.0 * p1_ + 1.0);
    case WaveletFamily::dog: return two_pi / std::sqrt(p1_ + 0.5);
  }
  return 0.0;
}

double Wavelet::coi_factor() const {
  switch (family_) {
    case WaveletFamily::morlet: return std::numbers::sqrt2;
    case WaveletFamily::morse: return std::numbers::sqrt2 * std::sqrt(p1_ * p2_) / peak_;
    case WaveletFamily::paul: return 1.0 / std::numbers::sqrt2;
    case WaveletFamily::dog: return std::numbers::sqrt2;
  }
  return 0.0;
}

Wavelet::Band Wavelet::band(double tolerance) const {
  PHM_CHECK(tolerance > 0.0 && tolerance < 1.0, "phm::cwt::Wavelet::band", "tolerance must be in (0, 1), got ",
            tolerance);
  const double target = std::log(tolerance);
  // log_relative is unimodal on u > 0 with maximum 0 at u_p: bisect each side.
  const auto bisect = [&](double below, double above) {  // f(below) >= target > f(above) or reverse
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (below + above);
      if (log_relative(mid) >= target) below = mid;
      else above = mid;
    }
    return 0.5 * (below + above);
  };
  double lo = 0.0;
  const double tiny = peak_ * 1e-12;
  if (log_relative(tiny) < target) lo = bisect(peak_, tiny);
  double hi = 2.0 * peak_ + 1.0;
  while (log_relative(hi) >= target) hi *= 2.0;
  hi = bisect(peak_, hi);
  return {lo, hi};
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
