// phm::health quality metrics of a health indicator: monotonicity, trendability and
// prognosability (Coble & Hines 2009, as in MATLAB's Predictive Maintenance Toolbox) and
// separability (area under the ROC curve).
#ifndef PHM_HEALTH_METRICS_HPP
#define PHM_HEALTH_METRICS_HPP

#include <phm/core.hpp>

#include <vector>

namespace phm::health {

/**
 * @brief Mon = (1/M) Σ_j |Σ_k sgn(x_j(k+1) − x_j(k))| / (N_j − 1), sgn(0) = 0
 *        (Coble & Hines 2009; MATLAB `monotonicity`, method "sign"). In [0, 1].
 * @param sequences M >= 1 HI trajectories, each of length >= 2, from start to failure.
 */
[[nodiscard]] double monotonicity(const std::vector<Vector>& sequences);

/**
 * @brief Tr = min_{j,k} |corr(x_j, x_k)| (Pearson) over all pairs (Coble & Hines 2009; MATLAB
 *        `trendability`). The trajectories must have equal lengths (no resampling is done here).
 *        A constant trajectory has correlation 0 with any other; M = 1 gives 1. In [0, 1].
 */
[[nodiscard]] double trendability(const std::vector<Vector>& sequences);

/**
 * @brief Pr = exp(−std_j(x_j(N_j)) / mean_j |x_j(1) − x_j(N_j)|) with the sample standard
 *        deviation (ddof = 1, as MATLAB `std`); M = 1 gives 1, a zero mean range gives 0.
 */
[[nodiscard]] double prognosability(const std::vector<Vector>& sequences);

// Separability (area under the ROC curve of a degraded mode against the healthy windows) is
// phm::rank_auc(positives, negatives) of phm/core/statistics.hpp, shared with phm::features.

/// The metrics of one indicator, side by side in reports.
struct QualityMetrics {
  double monotonicity = 0, trendability = 0, prognosability = 0;  ///< over window-wise trajectories
  double median_monotonicity = 0;  ///< monotonicity of the sequence of mode medians (Eq. (4))
  double mean_auc = 0, min_auc = 0;  ///< over the non-healthy modes, against the healthy windows
};

/**
 * @brief Quality of an indicator over modes ordered by severity (`order`, e.g. M0..M9): window
 *        trajectory j is the j-th window of every mode in `order` (all modes truncated to the
 *        shortest one), so Mon/Tr/Pr measure how consistently HI grows along the degradation
 *        path; the AUCs compare every mode not in `healthy_modes` with the healthy windows.
 * @throws phm::invalid_argument on a size mismatch, fewer than 2 modes in `order`, or an empty mode.
 */
[[nodiscard]] QualityMetrics quality_metrics(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes,
                                             const std::vector<int>& order, const std::vector<int>& healthy_modes);

}  // namespace phm::health

#endif  // PHM_HEALTH_METRICS_HPP
