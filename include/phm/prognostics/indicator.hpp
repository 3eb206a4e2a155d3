// phm::prognostics — run-to-failure health indicators: robust per-unit baselines, causal
// smoothing, and a fused indicator whose weights are learned on training units.
#ifndef PHM_PROGNOSTICS_INDICATOR_HPP
#define PHM_PROGNOSTICS_INDICATOR_HPP

#include <phm/core.hpp>
#include <phm/prognostics/fleet.hpp>
#include <phm/prognostics/rul_estimator.hpp>

#include <vector>

namespace phm::prognostics {

/// Robust location and scale of each column: the median and 1.4826·MAD (the MAD scaled to be
/// the standard deviation of Gaussian data, Hampel 1974). A column with zero MAD falls back to
/// the population standard deviation, then to 1, so it maps to 0, never to NaN.
struct RobustScale {
  Vector location;
  Vector scale;
  [[nodiscard]] static RobustScale fit(const Eigen::Ref<const Matrix>& X);
  /// (X − location) / scale row by row.
  [[nodiscard]] Matrix transform(const Eigen::Ref<const Matrix>& X) const;
};

/// Median of `values` (mean of the two middle values for an even count). @pre non-empty.
[[nodiscard]] double robust_median(std::vector<double> values);
/// Linear-interpolation quantile (numpy's default) of `values`; +inf entries sort last and a
/// quantile touching one is +inf. @pre non-empty, p in [0, 1].
[[nodiscard]] double quantile_with_infinity(std::vector<double> values, double p);

/// Causal trailing moving median: y_i = median(x_{max(0, i−w+1)}, ..., x_i).
[[nodiscard]] Vector moving_median(const Eigen::Ref<const Vector>& x, Index window);
/// Causal exponentially weighted moving average y_0 = x_0, y_i = α x_i + (1 − α) y_{i−1}.
[[nodiscard]] Vector ewma(const Eigen::Ref<const Vector>& x, double alpha);
/// The smoothing selected by `options` (causal in every case). @throws on window < 1 or α outside (0, 1].
[[nodiscard]] Vector smooth(const Eigen::Ref<const Vector>& x, const SmoothingOptions& options);

/// `x` resampled by linear interpolation at `points` equally spaced life fractions
/// (time − time[0]) / (time[last] − time[0]) in [0, 1]: makes units of unequal length comparable.
[[nodiscard]] Vector resample_life_fraction(const Eigen::Ref<const Vector>& time, const Eigen::Ref<const Vector>& x,
                                            Index points);

/// Indicator quality on run-to-failure trajectories of unequal lengths (Coble & Hines 2009):
/// monotonicity (sign method, on the series as given), trendability (min pairwise |Pearson|
/// after resampling every series at `points` life fractions) and prognosability
/// exp(−std(end values) / mean |start − end|). `criterion` = their mean, what fused weights maximise.
struct IndicatorQuality {
  double monotonicity = 0, trendability = 0, prognosability = 0, criterion = 0;
};
[[nodiscard]] IndicatorQuality indicator_quality(const std::vector<Vector>& times, const std::vector<Vector>& series,
                                                 Index points = 100);

/// Options of learn_fused_weights().
struct FusionOptions {
  SmoothingOptions smoothing{};
  Index max_features = 6;           ///< at most this many non-zero weights
  Index resample_points = 100;      ///< life-fraction grid of the trendability
};

/// Result of learn_fused_weights(): w with Σ|w_j| = 1, and the quality reached.
struct FusionResult {
  Vector weights;
  IndicatorQuality quality;
};

/**
 * @brief Fused indicator HI = Z w on baseline-standardised features Z (one matrix per unit,
 *        rows in time order), with weights chosen greedily: each feature gets the sign of its mean
 *        Spearman-free trend (Pearson with time over the units); starting from the best single
 *        signed feature, the feature (and weight in {½, 1, 2} relative to the current total)
 *        that most increases indicator_quality().criterion of the smoothed HI is added, until no
 *        addition helps or max_features is reached.
 * @throws phm::invalid_argument on fewer than 2 units or mismatched columns.
 */
[[nodiscard]] FusionResult learn_fused_weights(const std::vector<Vector>& times, const std::vector<Matrix>& standardized,
                                               const FusionOptions& options = {});

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_INDICATOR_HPP
