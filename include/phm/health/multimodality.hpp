// phm::health — how many clusters the healthy set has and how far apart they are:
// the BIC choice of phm::gmm (reference scenario: full covariance, K = 1…8, 5 restarts, reg 1e-6, seed 42)
// and the separation of the chosen components (paper §4: healthy data under trapezoidal
// operation are multi-modal). It lives in phm::health, not phm::features, because it fits
// mixtures: the §4 diagnostic needs the §5 model, and §4 must not import §5.
#ifndef PHM_HEALTH_MULTIMODALITY_HPP
#define PHM_HEALTH_MULTIMODALITY_HPP

#include <phm/core.hpp>
#include <phm/features/mahalanobis.hpp>
#include <phm/gmm.hpp>

#include <vector>

namespace phm::health {

/// The clusters of a healthy set as BIC sees them.
struct HealthyClusters {
  Index n_components = 0;       ///< K with the smallest BIC (1 = one Gaussian suffices)
  std::vector<Index> k;         ///< every K of the chosen covariance type that could be fitted, ascending
  std::vector<double> bic;      ///< BIC of each (lower is better)
  gmm::GaussianMixture mixture;  ///< the chosen fit
  /// K × K: D²_ab = (μ_a − μ_b)ᵀ ((Σ_a + Σ_b)/2)⁻¹ (μ_a − μ_b), the squared distance between two
  /// component means in units of their average covariance (8 × the mean term of the Bhattacharyya
  /// distance). Above ≈ 16 (4 σ) two components hardly overlap. Zero diagonal.
  Matrix separation;
  /// Smallest off-diagonal entry of `separation` (+∞ when K = 1): the least separated pair.
  double min_separation = 0.0;
};

/**
 * @brief Fit Gaussian mixtures over the grid of `options` (default the reference scenario's: full covariance,
 * K = 1…8) to the healthy windows, keep the BIC-best, and measure how separated its components are.
 * @param healthy N × D healthy windows, normally standardized
 * @throws as phm::gmm::select() (invalid options, too few rows, no candidate fitted).
 */
[[nodiscard]] HealthyClusters healthy_clusters(const Eigen::Ref<const Matrix>& healthy,
                                               const gmm::SelectOptions& options = {});

/**
 * @brief D² of every component mean of `mixture` under a single-Gaussian model: where the
 * healthy clusters' centres lie relative to the one-Gaussian ellipse (paper Fig. 5). Values above
 * model.threshold() mean a whole healthy cluster sits outside the single-Gaussian threshold.
 * @throws phm::invalid_argument on a dimension mismatch.
 */
[[nodiscard]] Vector component_centre_d2(const features::MahalanobisModel& model, const gmm::GaussianMixture& mixture);

}  // namespace phm::health

#endif  // PHM_HEALTH_MULTIMODALITY_HPP
