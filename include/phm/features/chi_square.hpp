// phm::features — distributions for Mahalanobis thresholds: χ² (regularized incomplete gamma),
// Beta and F (regularized incomplete beta), cdfs and quantiles, implemented here (no external
// special-function library).
#ifndef PHM_FEATURES_CHI_SQUARE_HPP
#define PHM_FEATURES_CHI_SQUARE_HPP

namespace phm::features {

/**
 * @brief Regularized lower incomplete gamma P(a, x) = γ(a, x) / Γ(a).
 *
 * Power series for x < a + 1, Lentz's continued fraction for Q = 1 − P otherwise
 * (Abramowitz & Stegun 6.5.29 and 6.5.31); relative accuracy ≈ 1e-14.
 * @throws phm::invalid_argument if a <= 0, x < 0 or either is not finite.
 */
[[nodiscard]] double regularized_gamma_p(double a, double x);
/// Regularized upper incomplete gamma Q(a, x) = 1 − P(a, x), accurate in the upper tail.
[[nodiscard]] double regularized_gamma_q(double a, double x);

/// χ²(dof) cumulative distribution P(dof/2, x/2). @throws on dof <= 0 or non-finite arguments.
[[nodiscard]] double chi_square_cdf(double x, double dof);

/**
 * @brief χ²(dof) quantile: the x with chi_square_cdf(x, dof) = p.
 *
 * Newton's method on the cdf (the upper-tail form Q for p > 1/2), safeguarded by bisection
 * on a bracket found by doubling, iterated until the step is below 4 ε x. Returns 0 for p = 0 and
 * +∞ for p = 1. Used for the Mahalanobis threshold D² ≤ χ²_d(level).
 * @throws phm::invalid_argument if p is outside [0, 1] or dof is not positive and finite.
 */
[[nodiscard]] double chi_square_quantile(double p, double dof);

/**
 * @brief Regularized incomplete beta function I_x(a, b), by the continued fraction of
 * A&S 26.5.8 (modified Lentz), with the symmetry I_x(a, b) = 1 − I_{1−x}(b, a) where it
 * converges faster; relative accuracy ≈ 1e-14.
 * @throws phm::invalid_argument if a, b <= 0 or x ∉ [0, 1].
 */
[[nodiscard]] double regularized_beta(double a, double b, double x);

/// Beta(a, b) quantile: the x with I_x(a, b) = p (bisection-safeguarded Newton, like chi_square_quantile).
[[nodiscard]] double beta_quantile(double p, double a, double b);

/// F(d1, d2) quantile, from the Beta(d1/2, d2/2) quantile q as d2 q / (d1 (1 − q)).
[[nodiscard]] double f_quantile(double p, double d1, double d2);

}  // namespace phm::features

#endif  // PHM_FEATURES_CHI_SQUARE_HPP
