// phm::health references: mode medians (Eq. (4)), the healthy/failure reference levels
// (Eq. (6)) and the Normalized-RUL (Eq. (5)) of the paper.
#ifndef PHM_HEALTH_REFERENCE_HPP
#define PHM_HEALTH_REFERENCE_HPP

#include <phm/core.hpp>

#include <map>
#include <vector>

namespace phm::health {

/// Median of the values (mean of the two middle ones for an even count, as numpy).
/// @throws phm::invalid_argument on an empty or non-finite input.
[[nodiscard]] double median(const Eigen::Ref<const Vector>& values);

/**
 * @brief Healthy and failure references of a health indicator (Eq. (6) of the paper):
 *        HI_H = median of the healthy HI, σ_H = their standard deviation, HI_F = HI_H + k·σ_H.
 */
struct HealthReference {
  double hi_h = 0;     ///< healthy reference HI_H (median of healthy HI)
  double sigma_h = 0;  ///< standard deviation of healthy HI (ddof as chosen; default 0 = population)
  double k = 7;        ///< failure distance in σ_H (paper: 7)
  double hi_f = 0;     ///< failure reference HI_F = HI_H + k·σ_H

  /// References from the healthy windows' HI. `ddof` 0 (numpy's default, reference scenario) or 1.
  /// @throws phm::invalid_argument on empty/non-finite input, k <= 0 or σ_H = 0.
  [[nodiscard]] static HealthReference from_healthy(const Eigen::Ref<const Vector>& hi_healthy, double k = 7.0,
                                                    int ddof = 0);

  /// Normalized-RUL = clip(1 − (HI − HI_H)/(HI_F − HI_H), 0, 1) (Eq. (5)); 1 healthy, 0 failed.
  [[nodiscard]] double normalized_rul(double hi) const noexcept;
  /// Eq. (5) per value (per window).
  [[nodiscard]] Vector normalized_rul(const Eigen::Ref<const Vector>& hi) const;
};

/// HI_k = median{HI(t) | t in mode k} (Eq. (4)) for every mode label present, ascending.
/// @throws phm::invalid_argument on a size mismatch or empty input.
[[nodiscard]] std::map<int, double> mode_medians(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes);

/// HI values of the rows whose label is in `which`, in row order.
[[nodiscard]] Vector select_modes(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes,
                                  const std::vector<int>& which);

/// One row of the per-mode table.
struct ModeSummary {
  int mode = 0;
  Index count = 0;
  double median = 0;          ///< HI_k (Eq. (4))
  double mean = 0, std = 0;   ///< population std
  double q05 = 0, q95 = 0;    ///< 5 % and 95 % quantiles (linear interpolation, numpy default)
  double normalized_rul = 0;  ///< Eq. (5) applied to HI_k
  double median_window_rul = 0;  ///< median of the per-window Normalized-RUL
  double beyond_failure = 0;  ///< fraction of windows with HI >= HI_F
  double auc = 0;             ///< separability: P(HI_mode > HI_healthy) (AUC), see phm::rank_auc()
};

/// Per-mode table (modes ascending) of the indicator values against `reference`; the AUC of each
/// mode is computed against the windows of `healthy_modes`.
[[nodiscard]] std::vector<ModeSummary> mode_table(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes,
                                                  const HealthReference& reference,
                                                  const std::vector<int>& healthy_modes);

/// Linear-interpolation quantile (numpy's default method), p in [0, 1].
[[nodiscard]] double quantile(const Eigen::Ref<const Vector>& values, double p);

}  // namespace phm::health

#endif  // PHM_HEALTH_REFERENCE_HPP
