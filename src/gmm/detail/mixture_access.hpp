// phm::gmm::detail::MixtureAccess — the one door from the EM engine and the scoring kernels to
// GaussianMixture's factored state (internal; not installed).
#ifndef PHM_SRC_GMM_DETAIL_MIXTURE_ACCESS_HPP
#define PHM_SRC_GMM_DETAIL_MIXTURE_ACCESS_HPP

#include <phm/gmm/gaussian_mixture.hpp>

#include <vector>

namespace phm::gmm::detail {

struct MixtureAccess {
  /// full/tied: U_k = L_k⁻ᵀ per stored covariance; diag/spherical: empty.
  [[nodiscard]] static const std::vector<Matrix>& precision_factors(const GaussianMixture& m) noexcept {
    return m.prec_chol_;
  }
  /// K x d inverse standard deviations (diag/spherical only).
  [[nodiscard]] static const Matrix& inverse_sd(const GaussianMixture& m) noexcept { return m.inv_sd_; }
  /// Per component: log π_k − ½ d ln 2π − ½ log|Σ_k|.
  [[nodiscard]] static const Vector& log_constants(const GaussianMixture& m) noexcept { return m.log_const_; }
  /// GaussianMixture::assign_factored: set EM's parameters and factor them (bad component or −1).
  static Index assign(GaussianMixture& m, CovarianceType type, Vector weights, Matrix means,
                      std::vector<Matrix> covariances) {
    return m.assign_factored(type, std::move(weights), std::move(means), std::move(covariances));
  }
};

}  // namespace phm::gmm::detail

#endif  // PHM_SRC_GMM_DETAIL_MIXTURE_ACCESS_HPP
