// Rank statistics shared by §4 (features: separation of a mode from the healthy windows), §5
// (health: AUC of an indicator, its quality metrics) and the pipeline's claim checks. One
// implementation each, so that every module ranks the same way.
#ifndef PHM_CORE_STATISTICS_HPP
#define PHM_CORE_STATISTICS_HPP

#include <phm/core/types.hpp>

namespace phm {

/**
 * @brief Mid-ranks 1..n of `values` (ties get the mean of the ranks they span), as
 *        scipy.stats.rankdata(method="average"). @throws phm::invalid_argument on NaN.
 */
[[nodiscard]] Vector mid_ranks(const Eigen::Ref<const Vector>& values);

/**
 * @brief Area under the ROC curve of a detector thresholding the value: the probability that a
 *        random `positive` (e.g. degraded) exceeds a random `negative` (healthy), ties counting ½
 *        — the Mann–Whitney U statistic of the positives divided by n_pos·n_neg, from the mid-ranks
 *        of the pooled sample, O((n_pos + n_neg) log(n_pos + n_neg)). 0.5: no separation, 1: all
 *        positives above every negative. ±∞ are ordinary values.
 * @throws phm::invalid_argument if either set is empty or contains NaN.
 */
[[nodiscard]] double rank_auc(const Eigen::Ref<const Vector>& positives, const Eigen::Ref<const Vector>& negatives);

/**
 * @brief Spearman rank correlation: Pearson correlation of mid_ranks(x) and mid_ranks(y)
 *        (scipy.stats.spearmanr). Returns 0 (no monotone trend) when either side is constant,
 *        where SciPy returns NaN. @throws phm::invalid_argument on a size mismatch, fewer than 2
 *        values or NaN.
 */
[[nodiscard]] double spearman(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y);

/// spearman(0, 1, ..., n−1; y): how monotonically y grows along its order (1: strictly increasing).
[[nodiscard]] double spearman_with_order(const Eigen::Ref<const Vector>& y);

}  // namespace phm

#endif  // PHM_CORE_STATISTICS_HPP
