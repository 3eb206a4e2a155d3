// phm::features — principal component analysis by SVD (paper §4, Fig. 4).
#ifndef PHM_FEATURES_PCA_HPP
#define PHM_FEATURES_PCA_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>

namespace phm::features {

/**
 * @brief How PCA fixes the sign of each component (an SVD determines it only up to ±1).
 *
 * - `largest_loading_positive` (default): the loading (entry of the component vector) with the
 *   largest absolute value is positive; on a tie the first such entry decides. The sign then depends
 *   only on the components, not on the order or number of the rows of X: the rule of
 *   scikit-learn ≥ 1.5 (`svd_flip(u, v, u_based_decision=False)`).
 * - `largest_score_positive`: the score (entry of U) with the largest absolute value is positive; the
 *   rule of scikit-learn ≤ 1.4 (`svd_flip(u, v)`, u-based), e.g. the Debian 1.2.1 build, for exact
 *   comparison with those versions.
 */
enum class SignRule : std::uint8_t { largest_loading_positive, largest_score_positive };

/// Settings for Pca::fit().
struct PcaOptions {
  Index components = 0;                                ///< components kept; 0 = all, min(N, D)
  SignRule sign_rule = SignRule::largest_loading_positive;  ///< see SignRule
};

/**
 * @brief PCA of an N × D data set (rows are observations): the centred data X − μ are factored by a
 * thin SVD, X − μ = U S Vᵀ; the components are the rows of Vᵀ (scikit-learn's `components_`, k × D).
 *
 * explained_variance_k = s_k² / (N − 1) (unbiased, as scikit-learn), explained_variance_ratio_k =
 * s_k² / Σ_all s_j² (over all min(N, D) singular values, so kept ratios may sum to less than 1).
 * Scores are transform(X) = (X − μ) Vₖ; inverse_transform(Z) = Z Vₖᵀ + μ reconstructs exactly when
 * all components are kept. No whitening. Standardize first (Standardizer) when features have
 * different units, as the reference scenario does before every model.
 */
class Pca {
 public:
  Pca() = default;

  /// @throws phm::invalid_argument if X has fewer than 2 rows, no columns, non-finite entries, or
  ///         options.components is negative or larger than min(N, D).
  [[nodiscard]] static Pca fit(const Eigen::Ref<const Matrix>& X, const PcaOptions& options = {});

  [[nodiscard]] bool fitted() const noexcept { return mean_.size() > 0; }
  [[nodiscard]] Index dimension() const noexcept { return mean_.size(); }       ///< D
  [[nodiscard]] Index n_components() const noexcept { return components_.rows(); }  ///< k
  [[nodiscard]] Index n_samples() const noexcept { return n_samples_; }          ///< N used to fit
  [[nodiscard]] const Vector& mean() const noexcept { return mean_; }            ///< μ (D)
  /// k × D, row i = i-th principal axis (unit length, orthogonal rows), signs per SignRule.
  [[nodiscard]] const Matrix& components() const noexcept { return components_; }
  [[nodiscard]] const Vector& singular_values() const noexcept { return singular_values_; }     ///< s (k)
  [[nodiscard]] const Vector& explained_variance() const noexcept { return explained_variance_; }  ///< k
  [[nodiscard]] const Vector& explained_variance_ratio() const noexcept { return explained_variance_ratio_; }

  /// Scores (X − μ) Vₖ, N × k. @throws if X has the wrong number of columns or is not fitted.
  [[nodiscard]] Matrix transform(const Eigen::Ref<const Matrix>& X) const;
  /// Reconstruction Z Vₖᵀ + μ, N × D. @throws if Z does not have k columns.
  [[nodiscard]] Matrix inverse_transform(const Eigen::Ref<const Matrix>& Z) const;

  /// {"format": "phm.pca", "version": 1, "mean_", "components_" (rows), "singular_values_",
  ///  "explained_variance_", "explained_variance_ratio_", "n_samples_"} (scikit-learn names).
  [[nodiscard]] nlohmann::json to_json() const;
  /// @throws phm::invalid_argument on a wrong format/version or inconsistent sizes.
  [[nodiscard]] static Pca from_json(const nlohmann::json& j);

 private:
  Vector mean_;
  Matrix components_;
  Vector singular_values_;
  Vector explained_variance_;
  Vector explained_variance_ratio_;
  Index n_samples_ = 0;
};

}  // namespace phm::features

#endif  // PHM_FEATURES_PCA_HPP
