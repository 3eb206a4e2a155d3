// phm::gmm::GaussianMixture — a mixture of K Gaussians in d dimensions (Eq. (2) of the paper),
// its log-density and the parameter layouts of scikit-learn's GaussianMixture.
#ifndef PHM_GMM_GAUSSIAN_MIXTURE_HPP
#define PHM_GMM_GAUSSIAN_MIXTURE_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string_view>
#include <vector>

namespace phm::gmm {

/// Shape of the component covariances, with scikit-learn's names and storage layouts.
enum class CovarianceType {
  full,       ///< one d x d matrix per component;        covariances(): K matrices d x d
  tied,       ///< one d x d matrix shared by all;          covariances(): 1 matrix d x d
  diag,       ///< one diagonal per component;              covariances(): 1 matrix K x d
  spherical,  ///< one variance per component (s^2 I);      covariances(): 1 matrix K x 1
};

/// "full", "tied", "diag", "spherical".
[[nodiscard]] std::string_view to_string(CovarianceType type) noexcept;
/// Inverse of to_string(). @throws phm::invalid_argument listing the valid names.
[[nodiscard]] CovarianceType parse_covariance_type(std::string_view name);

/// Number of free parameters (scikit-learn `_n_parameters`): K·d means + K−1 weights + the
/// covariances: full K·d(d+1)/2, tied d(d+1)/2, diag K·d, spherical K.
[[nodiscard]] Index n_parameters(CovarianceType type, Index n_components, Index n_features) noexcept;

/// Samples drawn from a mixture, grouped by component as scikit-learn's `sample` does.
struct Sample {
  Matrix X;                   ///< n x d, one sample per row
  std::vector<Index> labels;  ///< component of each row
};

namespace detail {
struct MixtureAccess;  // src/gmm/detail/mixture_access.hpp
}  // namespace detail

/**
 * @brief Fitted (or user-given) parameters of a Gaussian mixture
 *        p(x) = Σ_k π_k N(x; μ_k, Σ_k)  (Eq. (2) of the paper).
 *
 * The covariances are stored as given and factored once, Σ = L·Lᵀ (Cholesky, lower L); every
 * log-density is computed from the *centred* point, log N = −½(d·ln 2π + ‖L⁻¹(x−μ)‖²) − Σ log L_ii,
 * so data far from the origin (e.g. values near 1e6 with a small spread) lose no precision.
 * Rows of X are observations (N x d). All scoring functions are const and thread-safe.
 */
class GaussianMixture {
 public:
  GaussianMixture() = default;

  /**
   * @brief Mixture from weights, means and covariances in scikit-learn's layout for `type`
   *        (see CovarianceType). Weights must be positive and are used as given (they must sum
   *        to 1 within 1e-8; they are renormalised exactly).
   * @throws phm::invalid_argument on a shape mismatch, a non-finite value, a non-positive weight
   *         or a covariance that is not symmetric positive definite (naming the component).
   */
  GaussianMixture(CovarianceType type, Vector weights, Matrix means, std::vector<Matrix> covariances);

  /// The same from precisions (inverse covariances, scikit-learn's `precisions_init` layout).
  [[nodiscard]] static GaussianMixture from_precisions(CovarianceType type, Vector weights, Matrix means,
                                                       const std::vector<Matrix>& precisions);

  [[nodiscard]] bool empty() const noexcept { return weights_.size() == 0; }
  [[nodiscard]] CovarianceType covariance_type() const noexcept { return type_; }
  [[nodiscard]] Index n_components() const noexcept { return weights_.size(); }
  [[nodiscard]] Index n_features() const noexcept { return means_.cols(); }
  /// K mixture weights π_k.
  [[nodiscard]] const Vector& weights() const noexcept { return weights_; }
  /// K x d, component means as rows.
  [[nodiscard]] const Matrix& means() const noexcept { return means_; }
  /// Covariances in scikit-learn's layout for covariance_type() (see CovarianceType).
  [[nodiscard]] const std::vector<Matrix>& covariances() const noexcept { return covariances_; }
  /// Full d x d covariance of component k, whatever the type.
  [[nodiscard]] Matrix covariance(Index k) const;
  /// Precisions Σ⁻¹ in scikit-learn's layout (`precisions_`).
  [[nodiscard]] std::vector<Matrix> precisions() const;
  /// Cholesky factors of the precisions in scikit-learn's layout (`precisions_cholesky_`):
  /// full/tied U = L⁻ᵀ (upper triangular, U·Uᵀ = Σ⁻¹); diag/spherical 1/σ.
  [[nodiscard]] std::vector<Matrix> precisions_cholesky() const;
  /// Number of free parameters, see gmm::n_parameters().
  [[nodiscard]] Index n_parameters() const noexcept { return gmm::n_parameters(type_, n_components(), n_features()); }

  /// log p(x) per row (scikit-learn `score_samples`), by log-sum-exp over components.
  /// `threads` = 0 uses the hardware concurrency; the result does not depend on it.
  [[nodiscard]] Vector score_samples(const Eigen::Ref<const Matrix>& X, unsigned threads = 1) const;
  /// Mean of score_samples(X) (scikit-learn `score`); weighted mean when weights are given.
  [[nodiscard]] double score(const Eigen::Ref<const Matrix>& X, unsigned threads = 1) const;
  /// N x K: log π_k + log N(x_n; μ_k, Σ_k) (scikit-learn `_estimate_weighted_log_prob`).
  [[nodiscard]] Matrix weighted_log_prob(const Eigen::Ref<const Matrix>& X) const;
  /// N x K posterior probabilities (responsibilities), rows sum to 1.
  [[nodiscard]] Matrix predict_proba(const Eigen::Ref<const Matrix>& X) const;
  /// Most probable component per row.
  [[nodiscard]] std::vector<Index> predict(const Eigen::Ref<const Matrix>& X) const;
  /// N x K squared Mahalanobis distances (x−μ_k)ᵀΣ_k⁻¹(x−μ_k) to every component.
  [[nodiscard]] Matrix mahalanobis_squared(const Eigen::Ref<const Matrix>& X) const;
  /// `n` samples (n >= 1) from the mixture, seeded; grouped by component like scikit-learn.
  [[nodiscard]] Sample sample(Index n, std::uint64_t seed = default_seed) const;

  /// Bayesian information criterion −2·N·score(X) + p·ln N (scikit-learn `bic`).
  [[nodiscard]] double bic(const Eigen::Ref<const Matrix>& X) const;
  /// Akaike information criterion −2·N·score(X) + 2p (scikit-learn `aic`).
  [[nodiscard]] double aic(const Eigen::Ref<const Matrix>& X) const;

  /// {"format": "phm.gmm", "version": 1, "covariance_type", "weights_", "means_",
  ///  "covariances_", "precisions_cholesky_"} with scikit-learn's attribute names and layouts.
  [[nodiscard]] nlohmann::json to_json() const;
  /// Inverse of to_json(). Also reads a plain scikit-learn dump (no "format" key) and accepts
  /// "precisions_" or "precisions_cholesky_" when "covariances_" is absent.
  /// @throws phm::invalid_argument on a malformed document.
  [[nodiscard]] static GaussianMixture from_json(const nlohmann::json& doc);

  /// Same parameters to the last bit.
  friend bool operator==(const GaussianMixture& a, const GaussianMixture& b);

 private:
  // The EM engine and the scoring kernels (src/gmm/detail/) read the factors and set EM's
  // parameters through detail::MixtureAccess; nothing else may.
  friend struct detail::MixtureAccess;
  /// Set parameters already known to have the right shapes (EM's M-step) and factor them;
  /// returns the first component whose covariance is not positive definite, or −1.
  /// On failure the object must not be used for scoring.
  Index assign_factored(CovarianceType type, Vector weights, Matrix means, std::vector<Matrix> covariances);
  Index try_factor();              // prec_chol_/inv_sd_/log_const_ from covariances_; bad component or −1
  void factor(const char* where);  // the same, throwing on failure

  CovarianceType type_ = CovarianceType::full;
  Vector weights_;
  Matrix means_;
  std::vector<Matrix> covariances_;
  std::vector<Matrix> prec_chol_;  // full/tied: U_k = L_k⁻ᵀ per stored covariance; diag/spherical: empty
  Matrix inv_sd_;      // K x d inverse standard deviations (diag/spherical only)
  Vector log_const_;   // per component: log π_k − ½ d ln 2π − ½ log|Σ_k|
};

}  // namespace phm::gmm

#endif  // PHM_GMM_GAUSSIAN_MIXTURE_HPP
