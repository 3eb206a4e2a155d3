// phm::features — the Mahalanobis-distance baseline: one Gaussian fitted to healthy windows
// (paper §4, Fig. 5), squared distances, χ² thresholds and the 2-D confidence ellipse.
#ifndef PHM_FEATURES_MAHALANOBIS_HPP
#define PHM_FEATURES_MAHALANOBIS_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Cholesky>

#include <cstdint>

namespace phm::features {

/// Which covariance estimate fit() uses.
enum class CovarianceEstimator : std::uint8_t {
  maximum_likelihood,  ///< (1/N) Σ (x−μ)(x−μ)ᵀ: scikit-learn EmpiricalCovariance and a K = 1 GMM (default)
  unbiased,            ///< 1/(N − 1) instead of 1/N
};

/**
 * @brief Which distribution threshold() takes the quantile of.
 *
 * With μ and the unbiased S estimated from n windows in d dimensions (docs/features.md; Tracy,
 * Young & Mason 1992):
 * - `chi_square`: χ²_d — μ, Σ known; the n → ∞ limit of both others (the reference scenario's choice);
 * - `hotelling_new`: a new, independent window (Phase II), D²_S ~ d(n+1)(n−1)/(n(n−d)) F(d, n−d);
 * - `hotelling_fitted`: a window that was part of the fit (Phase I), n D²_S/(n−1)² ~ Beta(d/2, (n−d−1)/2).
 * The Hotelling forms are rescaled to the model's estimator (D²_ML = n/(n−1) D²_S) and need n > d + 1.
 */
enum class ThresholdRule : std::uint8_t { chi_square, hotelling_new, hotelling_fitted };

/// Settings for MahalanobisModel::fit().
struct MahalanobisOptions {
  /// λ added to every diagonal entry of the covariance [feature unit²] before the Cholesky
  /// factorization, as scikit-learn's `reg_covar` (the reference scenario's 1e-6, chosen for standardized features).
  /// If Σ + λI is still not numerically positive definite, λ is raised to
  /// max(10 λ, 1e-12 · trace(Σ)/D) and the factorization retried (up to 30 times); the value finally
  /// used is regularization() and `regularization_raised()` reports whether it changed.
  double regularization = 1e-6;
  CovarianceEstimator estimator = CovarianceEstimator::maximum_likelihood;
};

/// Centre, semi-axes and orientation of a 2-D confidence ellipse.
struct EllipseAxes {
  Vector center;          ///< μ of the two coordinates (2)
  Vector semi_axes;       ///< sqrt(q λ_i), major first (2)
  double angle = 0.0;     ///< angle of the major axis to the first coordinate axis [rad], in (−π/2, π/2]
};

/**
 * @brief One Gaussian N(μ, Σ) as a health baseline: D²(x) = (x − μ)ᵀ Σ⁻¹ (x − μ), evaluated as
 * ‖L⁻¹(x − μ)‖² with Σ = L Lᵀ (a triangular solve, never an explicit inverse).
 *
 * For Gaussian data with known μ, Σ, D² ~ χ²(D), so threshold(0.95) = χ²_D(0.95) flags 5 % of
 * healthy windows. Paper §4 shows why this fails under multi-modal healthy data; the diagnostics
 * in diagnostics.hpp quantify it.
 */
class MahalanobisModel {
 public:
  MahalanobisModel() = default;
  /**
   * @brief A model from known parameters; the covariance is used as given (no regularization added).
   * @throws phm::invalid_argument on size mismatch, non-finite entries, an asymmetric covariance
   *         (relative 1e-10) or one that is not positive definite.
   */
  MahalanobisModel(Vector mean, Matrix covariance);

  /**
   * @brief Fit μ and Σ to healthy data X (N × D, rows are windows).
   * @throws phm::invalid_argument if X is non-finite, has no columns, or has N ≤ D rows (fewer
   *         samples than a full covariance needs), or options.regularization is negative/non-finite.
   */
  [[nodiscard]] static MahalanobisModel fit(const Eigen::Ref<const Matrix>& X, const MahalanobisOptions& options = {});

  [[nodiscard]] bool fitted() const noexcept { return mean_.size() > 0; }
  [[nodiscard]] Index dimension() const noexcept { return mean_.size(); }
  [[nodiscard]] const Vector& mean() const noexcept { return mean_; }
  /// Σ as used (including the regularization).
  [[nodiscard]] const Matrix& covariance() const noexcept { return covariance_; }
  /// Lower-triangular L with Σ = L Lᵀ.
  [[nodiscard]] Matrix cholesky_factor() const { return llt_.matrixL(); }
  [[nodiscard]] double regularization() const noexcept { return regularization_; }
  [[nodiscard]] bool regularization_raised() const noexcept { return regularization_raised_; }
  [[nodiscard]] Index n_samples() const noexcept { return n_samples_; }
  /// log det Σ = 2 Σ log L_ii.
  [[nodiscard]] double log_determinant() const;

  /// D² of every row of X (length N). @throws on a column-count mismatch, non-finite X or an unfitted model.
  [[nodiscard]] Vector squared_distance(const Eigen::Ref<const Matrix>& X) const;
  /// −log N(x; μ, Σ) = ½ D² + ½ log det(2πΣ) per row: what a one-component GMM's HI (Eq. 3) gives.
  [[nodiscard]] Vector negative_log_likelihood(const Eigen::Ref<const Matrix>& X) const;
  /**
   * @brief D² above which a window is flagged at `level` (reference scenario: 0.95, χ²_D: 15.507 for D = 8).
   * @throws if level ∉ (0, 1), or a Hotelling rule is asked of a model without a known sample
   *         count (constructed from parameters) or with n <= D + 1.
   */
  [[nodiscard]] double threshold(double level = 0.95, ThresholdRule rule = ThresholdRule::chi_square) const;
  /// The covariance estimator of the fit (maximum likelihood for a model built from parameters).
  [[nodiscard]] CovarianceEstimator estimator() const noexcept { return estimator_; }

  /**
   * @brief The confidence ellipse {x : D²(x) = χ²_2(level)} of coordinates (i, j) for plotting
   * (the marginal Gaussian of those two coordinates: μ_ij, Σ_ij). For a 2-D model this is exactly
   * the set where D² equals threshold(level).
   * @return n_points × 2 points, counter-clockwise, the first repeated as the last (a closed curve).
   * @throws if n_points < 3, i == j, i or j out of range, or level ∉ (0, 1).
   */
  [[nodiscard]] Matrix ellipse(double level = 0.95, Index n_points = 101, Index i = 0, Index j = 1) const;
  /// The same ellipse as centre, semi-axes sqrt(χ²_2(level) λ) and major-axis angle.
  [[nodiscard]] EllipseAxes ellipse_axes(double level = 0.95, Index i = 0, Index j = 1) const;

  /// {"format": "phm.mahalanobis", "version": 1, "mean", "covariance" (rows), "regularization",
  ///  "n_samples", "estimator" ("maximum_likelihood" | "unbiased")}. The stored covariance already includes the regularization.
  [[nodiscard]] nlohmann::json to_json() const;
  /// @throws phm::invalid_argument on a wrong format/version or invalid parameters.
  [[nodiscard]] static MahalanobisModel from_json(const nlohmann::json& j);

 private:
  void check_fitted(const char* where) const;
  Matrix sub_covariance(Index i, Index j, const char* where) const;

  Vector mean_;
  Matrix covariance_;
  Eigen::LLT<Matrix> llt_;
  double regularization_ = 0.0;
  bool regularization_raised_ = false;
  Index n_samples_ = 0;
  CovarianceEstimator estimator_ = CovarianceEstimator::maximum_likelihood;
};

}  // namespace phm::features

#endif  // PHM_FEATURES_MAHALANOBIS_HPP
