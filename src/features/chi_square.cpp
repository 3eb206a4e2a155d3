// phm::features χ² distribution: incomplete gamma functions, cdf, quantile.
#include <phm/features/chi_square.hpp>

#include <phm/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace phm::features {

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

/// "<what> must be positive and finite, got <values>": shapes and degrees of freedom.
template <class... Rest> void check_positive_finite(const char* where, const char* what, double first, Rest... rest) {
  if ((std::isfinite(first) && first > 0.0) && ((std::isfinite(rest) && rest > 0.0) && ...)) return;
  std::string got = ::phm::detail::concat(first);
  ((got += ", " + ::phm::detail::concat(rest)), ...);
  ::phm::detail::raise<invalid_argument>(where, ": ", what, " must be positive and finite, got ", got);
}

/// "<what> must be in [0, 1], got <p>": probabilities and the argument of the incomplete beta.
void check_unit_interval(const char* where, const char* what, double p) {
  PHM_CHECK(p >= 0.0 && p <= 1.0, where, what, " must be in [0, 1], got ", p);
}

void check_gamma_args(double a, double x, const char* where) {
  check_positive_finite(where, "shape a", a);
  PHM_CHECK(!std::isnan(x) && x >= 0.0, where, "x must be >= 0, got ", x);
}

/// log of the common prefactor x^a e^{−x} / Γ(a).
double log_prefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

/// P(a, x) by its power series Σ x^n / (a (a+1) … (a+n)) (A&S 6.5.29); converges fast for x < a + 1.
double gamma_p_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 10000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * eps) break;
  }
  return sum * std::exp(log_prefactor(a, x));
}

/// Q(a, x) by the continued fraction of A&S 6.5.31, evaluated with the modified Lentz method.
double gamma_q_fraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return std::exp(log_prefactor(a, x)) * h;
}

}  // namespace

double regularized_gamma_p(double a, double x) {
  check_gamma_args(a, x, "phm::features::regularized_gamma_p");
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? gamma_p_series(a, x) : 1.0 - gamma_q_fraction(a, x);
}

double regularized_gamma_q(double a, double x) {
  check_gamma_args(a, x, "phm::features::regularized_gamma_q");
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1.0 ? 1.0 - gamma_p_series(a, x) : gamma_q_fraction(a, x);
}

double chi_square_cdf(double x, double dof) {
  constexpr const char* where = "phm::features::chi_square_cdf";
  check_positive_finite(where, "degrees of freedom", dof);
  PHM_CHECK(!std::isnan(x), where, "x must not be NaN");
  if (x <= 0.0) return 0.0;
  return regularized_gamma_p(dof / 2.0, x / 2.0);
}

double chi_square_quantile(double p, double dof) {
  constexpr const char* where = "phm::features::chi_square_quantile";
  check_positive_finite(where, "degrees of freedom", dof);
  check_unit_interval(where, "probability p", p);
  if (p == 0.0) return 0.0;
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  const double a = dof / 2.0;
  const bool upper = p > 0.5;
  const double q = 1.0 - p;  // exact for p > 1/2 (Sterbenz)
  // f is increasing in x and vanishes at the quantile; for p > 1/2 the upper tail keeps precision.
  const auto f = [&](double x) {
    return upper ? q - regularized_gamma_q(a, x / 2.0) : regularized_gamma_p(a, x / 2.0) - p;
  };
  const auto density = [&](double x) {
    return std::exp((a - 1.0) * std::log(x) - x / 2.0 - a * std::log(2.0) - std::lgamma(a));
  };
  double lo = 0.0;
  double hi = std::max(dof, 1.0);
  while (f(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
  }
  double x = dof > lo && dof < hi ? dof : 0.5 * (lo + hi);
  for (int iter = 0; iter < 500; ++iter) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    (fx < 0.0 ? lo : hi) = x;
    const double dens = density(x);
    double next = dens > 0.0 && std::isfinite(dens) ? x - fx / dens : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 4.0 * eps * x || hi - lo <= 4.0 * eps * hi) return next;
    x = next;
  }
  return x;
}

namespace {

/// Continued fraction of I_x(a, b) (A&S 26.5.8) by the modified Lentz method; converges for x < (a+1)/(a+b+2).
double beta_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 10000; ++m) {
    const double m2 = 2.0 * m;
    // Even step.
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}

double log_beta_prefactor(double a, double b, double x) {
  return std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
}

}  // namespace

double regularized_beta(double a, double b, double x) {
  constexpr const char* where = "phm::features::regularized_beta";
  check_positive_finite(where, "shapes a, b", a, b);
  check_unit_interval(where, "x", x);
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  const double front = std::exp(log_beta_prefactor(a, b, x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double beta_quantile(double p, double a, double b) {
  constexpr const char* where = "phm::features::beta_quantile";
  check_positive_finite(where, "shapes a, b", a, b);
  check_unit_interval(where, "probability p", p);
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  const double log_norm = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  double lo = 0.0;
  double hi = 1.0;
  double x = a / (a + b);  // the mean
  for (int iter = 0; iter < 500; ++iter) {
    const double fx = regularized_beta(a, b, x) - p;
    if (fx == 0.0) return x;
    (fx < 0.0 ? lo : hi) = x;
    const double dens = std::exp(log_norm + (a - 1.0) * std::log(x) + (b - 1.0) * std::log1p(-x));
    double next = dens > 0.0 && std::isfinite(dens) ? x - fx / dens : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 4.0 * eps * x || hi - lo <= 4.0 * eps * hi) return next;
    x = next;
  }
  return x;
}

double f_quantile(double p, double d1, double d2) {
  constexpr const char* where = "phm::features::f_quantile";
  check_positive_finite(where, "degrees of freedom", d1, d2);
  const double q = beta_quantile(p, d1 / 2.0, d2 / 2.0);
  if (q >= 1.0) return std::numeric_limits<double>::infinity();
  return d2 * q / (d1 * (1.0 - q));
}

}  // namespace phm::features
