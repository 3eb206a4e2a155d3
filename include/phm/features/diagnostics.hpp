// phm::features — numbers that make paper §4's argument: how a single-Gaussian Mahalanobis
// baseline behaves on multi-modal healthy data and how well it separates degraded modes.
#ifndef PHM_FEATURES_DIAGNOSTICS_HPP
#define PHM_FEATURES_DIAGNOSTICS_HPP

#include <phm/core.hpp>
#include <phm/features/mahalanobis.hpp>

#include <string>
#include <vector>

namespace phm::features {

/// Fraction of `values` strictly above `threshold` (0 for an empty vector).
[[nodiscard]] double exceedance_rate(const Eigen::Ref<const Vector>& values, double threshold);

/**
 * @brief False-alarm rate of the Mahalanobis threshold: the fraction of held-out healthy windows
 * whose D² exceeds χ²_D(level). A single Gaussian that fits the healthy data gives ≈ 1 − level;
 * multi-modal healthy data (paper §4 (i)) typically give more.
 * @throws as MahalanobisModel::squared_distance() and threshold().
 */
[[nodiscard]] double false_alarm_rate(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& healthy,
                                      double level = 0.95);

/// The Mann–Whitney AUC, P(positive > negative) + ½ P(tie): the one implementation in phm/core/statistics.hpp.
using phm::rank_auc;

/// How a single-Gaussian model fits the healthy set it should describe.
struct GaussianFitCheck {
  double mean_d2 = 0.0;       ///< mean D² (D for a Gaussian fitted by maximum likelihood on these data)
  double median_d2 = 0.0;     ///< median D²; χ²_D median for Gaussian data
  double chi2_median = 0.0;   ///< χ²_D(0.5)
  double ks_statistic = 0.0;  ///< sup |F_n(D²) − F_χ²(D)(D²)| (Kolmogorov–Smirnov distance)
  double exceedance = 0.0;    ///< fraction above χ²_D(level)
  double level = 0.95;        ///< the level used for `exceedance`
};

/**
 * @brief Compare the distribution of D² over healthy windows with χ²(D), what it would be if the
 * healthy data were one Gaussian. A large KS distance and an exceedance far from 1 − level are the
 * quantitative form of "healthy data are multi-modal" (paper §4, Fig. 5).
 * @throws as MahalanobisModel::squared_distance(); phm::invalid_argument if `healthy` has no rows.
 */
[[nodiscard]] GaussianFitCheck gaussian_fit_check(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& healthy,
                                                  double level = 0.95);

/// D² statistics of the windows of one mode (label).
struct ModeSeparation {
  std::string label;            ///< mode name as given
  Index count = 0;              ///< windows of the mode
  double median_d2 = 0.0;       ///< median D² (the Mahalanobis analogue of Eq. (4)'s HI_k)
  double mean_d2 = 0.0;         ///< mean D²
  double exceedance = 0.0;      ///< fraction above χ²_D(level): false alarms for healthy modes, detections otherwise
  double centroid_d2 = 0.0;     ///< D² of the mode's mean feature vector (how far its centre lies)
  double auc_vs_reference = 0.0;  ///< rank_auc(D² of this mode, D² of the reference windows)
};

/**
 * @brief Per-mode separation under the Mahalanobis model: for every distinct label (in order of
 * first appearance) the D² median, mean, exceedance of χ²_D(level), centroid D², and the AUC of D²
 * against the `reference` windows (normally held-out healthy windows).
 * @param X       N × D windows (same feature space as the model)
 * @param labels  N mode labels
 * @throws phm::invalid_argument if labels.size() != N, `reference` is empty, or dimensions mismatch.
 */
[[nodiscard]] std::vector<ModeSeparation> mode_separation(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& X,
                                                          const std::vector<std::string>& labels,
                                                          const Eigen::Ref<const Matrix>& reference, double level = 0.95);

/// Median of a vector (mean of the two middle values for an even count). @throws if empty or NaN.
[[nodiscard]] double median(const Eigen::Ref<const Vector>& values);

}  // namespace phm::features

#endif  // PHM_FEATURES_DIAGNOSTICS_HPP
