// phm::prognostics — the outcome of a RUL prediction: a distribution summarised by quantiles,
// with a status for the outcomes that are not a finite crossing (never crossing, already failed).
#ifndef PHM_PROGNOSTICS_RUL_DISTRIBUTION_HPP
#define PHM_PROGNOSTICS_RUL_DISTRIBUTION_HPP

#include <phm/core.hpp>

#include <limits>
#include <string_view>
#include <vector>

namespace phm::prognostics {

/// What a prediction is (numerical outcomes are statuses, never exceptions: docs/error_handling.md).
enum class RulStatus {
  ok,              ///< the median crossing lies within the horizon; rul = median RUL
  beyond_horizon,  ///< the median prediction does not reach the threshold within the model's horizon:
                   ///< rul = horizon − age (a lower bound), upper = +inf
  already_failed,  ///< the current (smoothed) indicator is at or above the threshold: rul = lower = upper = 0
  insufficient_data,  ///< too few rows for the unit's healthy baseline: rul from the lifetime
                      ///< (Weibull) model of the training fleet, which only needs the age
};

/// "ok", "beyond_horizon", "already_failed", "insufficient_data".
[[nodiscard]] std::string_view to_string(RulStatus status) noexcept;
/// Inverse of to_string(). @throws phm::invalid_argument naming the unknown text.
[[nodiscard]] RulStatus rul_status_from_string(std::string_view text);

/// A RUL distribution in the input's time unit, summarised.
struct RulDistribution {
  double median = 0;  ///< point prediction (the 50 % quantile; the horizon when beyond_horizon)
  double point = 0;   ///< the PredictSettings::point_quantile quantile (= median by default); horizon − age if it does not cross
  double mean = 0;    ///< mean over the finite part (samples that cross within the horizon)
  double lower = 0;   ///< (1 − level)/2 quantile
  double upper = 0;   ///< (1 + level)/2 quantile; +inf when that quantile does not cross within the horizon
  double level = 0.9;
  double probability_beyond_horizon = 0;  ///< share of the distribution that never crosses within the horizon
  RulStatus status = RulStatus::ok;
  /// RUL quantiles at (k + ½)/K, k = 0 … K − 1, when PredictSettings::quantile_grid = K > 0 (+inf where
  /// the quantile does not cross within the horizon); empty otherwise.
  std::vector<double> quantiles;
};

inline constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_RUL_DISTRIBUTION_HPP
