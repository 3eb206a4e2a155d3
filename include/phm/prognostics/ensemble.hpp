// phm::prognostics — combining predictive RUL distributions and calibrating their intervals:
//   * a mixture of several models' RUL distributions (each summarised by a quantile grid),
//   * stacking weights that maximise the leave-one-unit-out log score of the mixture
//     (Yao, Vehtari, Simpson & Gelman 2018, "Using stacking to average Bayesian predictive distributions"),
//   * split-conformal calibration of interval widths from leave-one-unit-out residuals
//     (conformalised quantile regression, Romano, Patterson & Candès 2019). See docs/prognostics.md.
#ifndef PHM_PROGNOSTICS_ENSEMBLE_HPP
#define PHM_PROGNOSTICS_ENSEMBLE_HPP

#include <phm/core.hpp>
#include <phm/prognostics/degradation.hpp>
#include <phm/prognostics/rul_distribution.hpp>
#include <phm/prognostics/rul_estimator.hpp>

#include <vector>

namespace phm::prognostics {

/**
 * @brief The mixture Σ_m w_m F_m of member RUL distributions, each given by its quantile grid (K atoms of
 *        mass 1/K at the quantiles (k + ½)/K, RulDistribution::quantiles, +inf allowed): K·M weighted
 *        atoms. A quantile p of the mixture interpolates linearly between the atoms whose mid-cumulative
 *        weights C_i = (Σ_{j<i} w_j + w_i/2)/Σw bracket p (the equal-weight grid reproduces its own quantiles).
 *        Summaries as summarize_rul_samples (status beyond_horizon when the median does not cross).
 * @throws phm::invalid_argument on no members, a weight < 0 or all zero, or grids of different or zero size.
 */
[[nodiscard]] RulDistribution mix_rul_distributions(const std::vector<RulDistribution>& members,
                                                    const std::vector<double>& weights, double age,
                                                    const PredictSettings& settings);

/// Gaussian-kernel density of the quantile-grid atoms at y: (1/K) Σ_k φ((y − q_k)/h)/h over the finite atoms
/// (the mass beyond the horizon has no density at a finite y). @pre bandwidth > 0.
[[nodiscard]] double grid_density(const std::vector<double>& quantiles, double y, double bandwidth);

/**
 * @brief Stacking weights w (w_m ≥ 0, Σ w_m = 1) maximising Σ_i log Σ_m w_m p_{i,m} over the rows i of
 *        `density` (one column per model, p_{i,m} = model m's predictive density at row i's truth), by the EM
 *        fixed point w_m ← mean_i w_m p_{i,m} / Σ_k w_k p_{i,k} (the objective is concave in w, so it converges
 *        to the maximum). A row where every model has zero density carries no information and is skipped.
 * @throws phm::invalid_argument on an empty matrix, a negative or non-finite density.
 */
[[nodiscard]] std::vector<double> stacking_weights(const Matrix& density, int iterations = 1000);

/**
 * @brief Split-conformal interval calibration (Romano et al. 2019, Eq. 6–7) on a scale g: g(r) = r
 *        (additive) or g(r) = log(r + shift) (log). Nonconformity of a calibration row:
 *        E_i = max(g(l_i) − g(y_i), g(y_i) − g(u_i)); q = the ⌈(n + 1)·level⌉-th smallest E_i (+inf when that
 *        exceeds n); a new interval is [g⁻¹(g(l) − q), g⁻¹(g(u) + q)], the lower end clamped at 0. Under
 *        exchangeability of the calibration rows and the new row the coverage is ≥ level (and < level + 1/(n + 1)
 *        without ties). q may be negative: intervals that are too wide shrink.
 */
struct IntervalCalibration {
  CalibrationKind kind = CalibrationKind::none;
  double offset = 0;  ///< q on the scale g
  double shift = 0;   ///< c of the log scale (time units)

  /// The calibrated interval (identity when kind == none).
  void apply(double& lower, double& upper) const;
  [[nodiscard]] double to_scale(double r) const;
  [[nodiscard]] double from_scale(double g) const;
};

/// Fit the calibration on rows (lower, upper, truth). @throws phm::invalid_argument on mismatched sizes, no
/// rows, level outside (0, 1), a non-positive shift for the log scale, or NaN.
[[nodiscard]] IntervalCalibration calibrate_intervals(const std::vector<double>& lower, const std::vector<double>& upper,
                                                      const std::vector<double>& truth, double level,
                                                      CalibrationKind kind, double shift);

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_ENSEMBLE_HPP
