#include <phm/features.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using namespace phm::features;

TEST_CASE("chi_square_quantile: matches scipy.stats.chi2.ppf", "[features][reference]") {
  const auto& rows = phm_test::features_reference().at("chi2").at("quantile");
  double worst = 0.0;
  for (const auto& r : rows) {
    const double dof = r[0], p = r[1], expected = r[2];
    worst = std::max(worst, std::abs(chi_square_quantile(p, dof) - expected) / expected);
  }
  // Newton to 4 ulp on a cdf accurate to ~1e-14: quantiles agree to 1e-12 relative even at p = 1e-6.
  CHECK(worst < 1e-12);
  // The notes' table (scipy): d = 8 at 95 %.
  CHECK(chi_square_quantile(0.95, 8) == Approx(15.507313055865453).epsilon(1e-13));
}

TEST_CASE("chi_square_cdf and incomplete gamma: match scipy", "[features][reference]") {
  const auto& ref = phm_test::features_reference().at("chi2");
  for (const auto& r : ref.at("cdf")) {
    const double expected = r[2];
    // Absolute 1e-14 near 0 or 1, relative 1e-13 otherwise.
    CHECK_THAT(chi_square_cdf(r[1], r[0]), IsClose(expected, {.abs = 1e-14, .rel = 1e-13}));
  }
  for (const auto& r : ref.at("gammainc")) {
    const double a = r[0], x = r[1], p = r[2], q = r[3];
    CHECK_THAT(regularized_gamma_p(a, x), IsClose(p, {.abs = 1e-15, .rel = 1e-13}));
    // Q keeps relative accuracy in the far upper tail (values down to ~1e-30).
    CHECK_THAT(regularized_gamma_q(a, x), IsClose(q, {.abs = 1e-300, .rel = 1e-12}));
  }
}

TEST_CASE("chi_square: closed forms for 2 degrees of freedom and round trips", "[features][unit]") {
  // χ²(2) is exponential with mean 2: F(x) = 1 − e^{−x/2}, quantile −2 log(1 − p).
  for (const double p : {1e-9, 0.1, 0.5, 0.95, 0.999, 1 - 1e-12}) {
    CHECK(chi_square_quantile(p, 2.0) == Approx(-2.0 * std::log1p(-p)).epsilon(1e-12));
  }
  for (const double dof : {0.5, 1.0, 7.0, 250.0})
    for (const double p : {0.001, 0.3, 0.95})
      CHECK(chi_square_cdf(chi_square_quantile(p, dof), dof) == Approx(p).epsilon(1e-12));
  CHECK(chi_square_quantile(0.0, 3.0) == 0.0);
  CHECK(std::isinf(chi_square_quantile(1.0, 3.0)));
  CHECK_THROWS_WITH(chi_square_quantile(1.5, 3.0), Catch::Contains("p must be in [0, 1], got 1.5"));
  CHECK_THROWS_WITH(chi_square_quantile(0.5, 0.0), Catch::Contains("degrees of freedom"));
  CHECK_THROWS_AS(regularized_gamma_p(-1.0, 1.0), phm::invalid_argument);
}

TEST_CASE("regularized_beta, beta_quantile, f_quantile: match scipy", "[features][reference]") {
  const auto& ref = phm_test::features_reference().at("beta");
  for (const auto& r : ref.at("betainc"))  // relative 1e-12, absolute 1e-15 near 0
    CHECK_THAT(regularized_beta(r[0], r[1], r[2]), IsClose(r[3].get<double>(), {.abs = 1e-15, .rel = 1e-12}));
  double worst = 0.0;
  for (const auto& r : ref.at("beta_ppf")) {
    const double expected = r[3];
    worst = std::max(worst, std::abs(beta_quantile(r[2], r[0], r[1]) - expected) / expected);
  }
  CHECK(worst < 1e-11);  // Newton to 4 ulp on a cdf accurate to ~1e-14; worst in the far tails
  worst = 0.0;
  for (const auto& r : ref.at("f_ppf")) {
    const double expected = r[3];
    worst = std::max(worst, std::abs(f_quantile(r[2], r[0], r[1]) - expected) / expected);
  }
  CHECK(worst < 1e-11);
  // Closed form: Beta(1, 1) is uniform, Beta(a, 1) has cdf x^a.
  CHECK(beta_quantile(0.3, 1.0, 1.0) == Approx(0.3).epsilon(1e-14));
  CHECK(regularized_beta(2.5, 1.0, 0.4) == Approx(std::pow(0.4, 2.5)).epsilon(1e-14));
  CHECK_THROWS_WITH(regularized_beta(1.0, 1.0, 1.5), Catch::Contains("x must be in [0, 1]"));
  CHECK_THROWS_WITH(f_quantile(0.5, 0.0, 3.0), Catch::Contains("degrees of freedom"));
}
