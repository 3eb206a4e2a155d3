// phm::prognostics — RUL accuracy metrics (Saxena et al. 2008/2010; PHM08 challenge score).
#ifndef PHM_PROGNOSTICS_METRICS_HPP
#define PHM_PROGNOSTICS_METRICS_HPP

#include <phm/core.hpp>

namespace phm::prognostics {

/// Sign conventions, named once:
///  * error d = predicted − true (PHM08): d > 0 is a LATE prediction (RUL over-estimated);
///  * Saxena's Δ = true − predicted = −d (used nowhere in this API, only in formulas quoted).

/// √(mean d²). @throws on empty, size mismatch or non-finite input.
[[nodiscard]] double rmse(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth);
/// mean |d|.
[[nodiscard]] double mae(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth);
/// mean d (> 0: late on average).
[[nodiscard]] double bias(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth);

/// Options of phm08_score().
struct Phm08Options {
  double early_scale = 13.0;  ///< a1 [time units]: early (d < 0) penalty e^{−d/a1} − 1
  double late_scale = 10.0;   ///< a2 [time units]: late (d >= 0) penalty e^{d/a2} − 1
  double time_scale = 1.0;    ///< multiplies d before scoring: the life [time units] of a normalised RUL of 1
};

/**
 * @brief PHM08 asymmetric score (Saxena, Goebel, Simon & Eklund 2008): S = Σ_j s_j with
 *        s_j = exp(−d_j/a1) − 1 for d_j < 0 and exp(d_j/a2) − 1 for d_j >= 0, d_j = time_scale·(pred − true).
 *
 * A sum (lower is better), not a mean. a1, a2 are in cycles/time units: on a normalised RUL in
 * [0, 1] set time_scale to the nominal life, or the asymmetry vanishes (e^{d/10} − 1 ≈ d/10).
 */
[[nodiscard]] double phm08_score(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth,
                                 const Phm08Options& options = {});

/// One unit's predictions over time (Saxena 2010 notation): at times t_i (strictly increasing),
/// the true RUL r*(i) and the predicted (point) RUL r(i), with the true end of life t_EoL.
struct RulTrajectory {
  Vector time;             ///< t_i [s or cycles]; t_P = time[0]
  Vector true_rul;         ///< r*(i) = t_EoL − t_i (not required to be exactly that, but > 0)
  Vector predicted_rul;    ///< r(i)
  double end_of_life = 0;  ///< t_EoL > every t_i
};

/// Result of alpha_lambda_accuracy().
struct AlphaLambdaResult {
  bool accurate = false;   ///< (1 − α) r*(i_λ) <= r(i_λ) <= (1 + α) r*(i_λ)
  Index index = 0;         ///< i_λ: first prediction at or after t_λ
  double time = 0.0;       ///< t_λ = t_P + λ (t_EoL − t_P)
  double lower = 0.0, upper = 0.0;  ///< the α-cone at i_λ
};

/**
 * @brief α-λ accuracy (Saxena 2010) for point predictions: at t_λ = t_P + λ(t_EoL − t_P) the
 *        prediction must lie in the cone [(1−α) r*, (1+α) r*] (both bounds, AND — the NASA MATLAB
 *        library's alphacalculate.m tests OR and is always true).
 * @throws if α < 0, λ outside [0, 1), or no prediction at or after t_λ.
 */
[[nodiscard]] AlphaLambdaResult alpha_lambda_accuracy(const RulTrajectory& trajectory, double alpha = 0.2,
                                                      double lambda = 0.5);

/// Result of prognostic_horizon().
struct PrognosticHorizonResult {
  bool reached = false;    ///< some prediction satisfied the criterion
  Index index = 0;         ///< i_α: the first such prediction
  double horizon = 0.0;    ///< PH = t_EoL − t_{i_α} (0 if not reached)
  double normalized = 0.0; ///< PH / (t_EoL − t_P)
};

/**
 * @brief Prognostic horizon (Saxena 2010) with the constant α-band r*(i) ± α·t_EoL: the first
 *        prediction inside the band (`stay_inside` = false), or the first from which every later
 *        prediction stays inside (`stay_inside` = true, the stricter variant).
 */
[[nodiscard]] PrognosticHorizonResult prognostic_horizon(const RulTrajectory& trajectory, double alpha = 0.1,
                                                         bool stay_inside = false);

/// RA at i_λ (Saxena 2010): 1 − |r*(i_λ) − r(i_λ)| / r*(i_λ), on the RUL (not on the absolute end-of-life time,
/// as ProgPy does, which inflates it). 1 is perfect; it can be negative.
[[nodiscard]] double relative_accuracy(const RulTrajectory& trajectory, double lambda = 0.5);

/// CRA (Saxena 2010) with uniform weights: the mean RA_i over the predictions with t_i <= t_λ
/// (λ in [0, 1]; the default 1 averages every prediction).
[[nodiscard]] double cumulative_relative_accuracy(const RulTrajectory& trajectory, double lambda = 1.0);

/// Monotonicity |Σ sign(r_{i+1} − r_i)| / (N − 1) of a trajectory (1: strictly monotone). N >= 2.
[[nodiscard]] double monotonicity(const Eigen::Ref<const Vector>& values);

/**
 * @brief Accuracy of one prediction in the IEEE PHM 2012 prognostic challenge (Nectoux et al. 2012,
 *        challenge rules §5.1): %Er = 100·(ActRUL − RUL)/ActRUL (> 0: early, the RUL was
 *        under-estimated) and A = exp(−ln(0.5)·Er/5) for Er <= 0, A = exp(+ln(0.5)·Er/20) for Er > 0,
 *        so A = 0.5 at 5 % late or 20 % early (late predictions are penalised four times harder).
 * @throws phm::invalid_argument unless actual_rul > 0 and both are finite.
 */
[[nodiscard]] double phm2012_accuracy(double predicted_rul, double actual_rul);
/// Percent error %Er of phm2012_accuracy().
[[nodiscard]] double phm2012_percent_error(double predicted_rul, double actual_rul);
/// The PHM 2012 score: mean of phm2012_accuracy() over the units (1 is perfect).
[[nodiscard]] double phm2012_score(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth);

/// Fraction of truth[i] inside [lower[i], upper[i]] (upper may be +inf). @throws on size mismatch or lower > upper.
[[nodiscard]] double interval_coverage(const Eigen::Ref<const Vector>& lower, const Eigen::Ref<const Vector>& upper,
                                       const Eigen::Ref<const Vector>& truth);

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_METRICS_HPP
