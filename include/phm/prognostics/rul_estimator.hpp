// phm::prognostics::RulEstimator — remaining useful life in the input's time unit, with an
// interval, from a fleet of run-to-failure units. It composes, in this order:
//   1. a per-unit healthy baseline (first N rows, or a fraction of the training lives) on which
//      each unit's features are standardised robustly (median / MAD), docs/prognostics.md §Baseline;
//   2. a health indicator on the standardised features (fused weights learned on the training units,
//      Mahalanobis D², GMM-NLL, or one named raw feature), smoothed causally (moving median, EWMA);
//   3. a failure threshold (learned from the training units' end-of-life indicator values, or a
//      user-given limit on the indicator or on a named raw feature);
//   4. a degradation / reliability model (exponential, linear, particle filter, similarity, Weibull),
//      or "auto": leave-one-unit-out selection on the training fleet scored by the PHM 2012 score
//      and the interval coverage.
// The estimator is a value type (copies share the immutable fitted state).
#ifndef PHM_PROGNOSTICS_RUL_ESTIMATOR_HPP
#define PHM_PROGNOSTICS_RUL_ESTIMATOR_HPP

#include <phm/core.hpp>
#include <phm/prognostics/fleet.hpp>
#include <phm/prognostics/rul_distribution.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace phm::prognostics {

/// One prediction of one unit at one time.
struct RulPrediction {
  std::string unit;
  double time = 0;       ///< the age the prediction is made at (the last row used)
  double rul = 0;        ///< point prediction = the options' point_quantile of the RUL distribution (median by default) [time unit]
  double lower = 0;      ///< lower bound of the `level` interval
  double upper = 0;      ///< upper bound (+inf when it does not cross within the horizon)
  RulStatus status = RulStatus::ok;
  double mean = 0;       ///< mean of the finite part of the distribution
  double level = 0.9;    ///< the interval's probability
  double indicator = 0;  ///< the smoothed health indicator at `time`
  double threshold = 0;  ///< the failure threshold on the indicator (point value)
  std::string model;     ///< the model that produced it ("exponential", "weibull", ...)
};

/// Which rows are the unit's healthy baseline.
struct BaselineOptions {
  Index rows = 0;         ///< > 0: the first `rows` rows of every unit
  double fraction = 0.1;  ///< used when rows == 0: fraction × the median training-unit row count (stored
                          ///< as a row count, since a cut-short unit's life is unknown)
  Index min_rows = 5;     ///< never fewer rows than this
  /// false: each unit's features are scaled by its own baseline 1.4826·MAD; true: by the median over
  /// the training units of those scales (location stays per unit). Per-unit scales follow each unit's
  /// own noise level; the fleet scale keeps the indicator comparable across units whose short
  /// baselines give noisy scale estimates.
  bool fleet_scale = false;
};

/// Health indicator on the baseline-standardised features.
enum class IndicatorKind {
  fused,        ///< Σ_j w_j z_j, weights learned on the training units (monotonicity/trendability/prognosability)
  mahalanobis,  ///< log(1 + D²) of the pooled baseline rows' Gaussian
  gmm_nll,      ///< GMM negative log-likelihood of the pooled baseline rows (phm::health)
  feature,      ///< one raw feature named by RulEstimatorOptions::indicator_feature (not standardised)
};

/// Causal smoothing of the indicator: the value at row i uses rows <= i only.
enum class SmoothingKind { none, moving_median, ewma };

struct SmoothingOptions {
  SmoothingKind kind = SmoothingKind::moving_median;
  Index window = 9;         ///< moving-median window (rows, trailing)
  double ewma_alpha = 0.2;  ///< s_i = α x_i + (1 − α) s_{i−1}
};

/// Degradation / reliability models. `ensemble`: a mixture of the candidates' predictive RUL
/// distributions with stacking weights from the leave-one-unit-out log score (docs/prognostics.md §Ensemble).
enum class ModelKind { automatic, exponential, linear, particle_filter, similarity, weibull, ensemble };

/// What the leave-one-unit-out selection scores a model's point predictions by.
enum class SelectionMetric {
  phm2012,  ///< the PHM 2012 challenge score (mean accuracy of the percent errors; higher is better)
  rmse,     ///< 1 − RMSE / mean true RUL (a normalised root-mean-square error; higher is better)
};

/// Interval calibration from the leave-one-unit-out residuals (split conformal, docs/prognostics.md §Calibration).
enum class CalibrationKind {
  none,      ///< the models' own intervals
  additive,  ///< [l − q, u + q] in time units (conformalised quantile regression, Romano et al. 2019)
  log,       ///< the same on g(r) = log(r + c), c = 1 % of the median training life: widths scale with the RUL
};

/// Where the failure threshold comes from.
struct ThresholdOptions {
  bool learned = true;  ///< true: from the training units' end-of-life (smoothed) indicator values
  /// learned: the point threshold is this quantile of the end-of-life values (0.5 = median).
  double quantile = 0.5;
  /// learned: sample the threshold from the end-of-life values when predicting (wider, honest intervals).
  bool sample_end_of_life = true;
  /// user limit: the value on the indicator scale, or on the raw feature `feature` when that is set
  /// (e.g. feature "ch1_peak", value 20 for a 20 g peak acceleration: the indicator becomes that feature).
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string feature;
};

struct RulEstimatorOptions {
  BaselineOptions baseline{};
  IndicatorKind indicator = IndicatorKind::fused;
  std::string indicator_feature;  ///< for IndicatorKind::feature
  SmoothingOptions smoothing{};
  ModelKind model = ModelKind::automatic;
  /// Candidates of the leave-one-unit-out selection (model == automatic); empty = all five.
  std::vector<ModelKind> candidates{};
  ThresholdOptions threshold{};
  double level = 0.9;           ///< default interval probability
  /// The reported point RUL is this quantile of the predictive RUL distribution. 0.5 (the median) minimises
  /// the expected absolute error; under an asymmetric score such as the PHM 2012 accuracy, where a late
  /// prediction costs 4× more per percent than an early one, the expected score is maximised by a lower
  /// quantile (docs/prognostics.md §Point estimate). The interval does not depend on it.
  double point_quantile = 0.5;
  /// Degradation onset switch (a hybrid of the lifetime and the degradation model). > 0: the unit's smoothed
  /// indicator is standardised on its own baseline rows, z = (HI − median_b)/(1.4826·MAD_b); until the first
  /// row with z > onset_z the unit counts as healthy and is predicted by the lifetime model (Weibull
  /// conditional survival of the training lives at its age); from that row on, by `model`. 0 = off. A trend
  /// fitted on a flat indicator extrapolates nowhere useful, and while the indicator carries no information
  /// the age is the best predictor (docs/prognostics.md §Onset).
  double onset_z = 0;
  /// Life fractions at which each held-out unit is cut in the leave-one-unit-out evaluation.
  std::vector<double> loo_cut_fractions{0.3, 0.5, 0.7, 0.9};
  /// > 0: instead of the fixed fractions, each held-out unit is cut at this many life fractions drawn
  /// uniformly between the smallest and the largest loo_cut_fractions (seeded per unit), like test units
  /// that were stopped at random ages.
  Index loo_random_cuts = 0;
  /// 0: leave one unit out; K >= 2: K folds, unit i held out in fold i mod K (cheaper on large fleets).
  Index loo_folds = 0;
  SelectionMetric selection_metric = SelectionMetric::phm2012;
  /// Interval calibration on the leave-one-unit-out rows of the chosen model (needs the evaluation,
  /// which runs also for a fixed model when this is not `none`).
  CalibrationKind calibration = CalibrationKind::none;
  double horizon_factor = 2.0;  ///< horizon = factor × the longest training life
  Index samples = 2000;         ///< Monte-Carlo samples / particles
  std::uint64_t seed = default_seed;
  unsigned threads = 1;         ///< leave-one-unit-out folds in parallel; 0 = hardware concurrency
};

/// One model's leave-one-unit-out result.
struct LooModelScore {
  std::string model;
  double score = 0;      ///< selection_metric over every (unit, cut): PHM 2012 score or 1 − RMSE/mean RUL
  double coverage = 0;   ///< fraction of (unit, cut) whose true RUL lies in [lower, upper]
  double criterion = 0;  ///< score − max(0, level − coverage): what the selection maximises
  std::vector<std::string> units;  ///< per (unit, cut) row
  std::vector<double> cut_time, true_rul, predicted_rul, lower, upper;
};

/// The leave-one-unit-out report of the selection (empty models when none was run).
struct LooReport {
  std::vector<LooModelScore> models;
  std::string chosen;
  /// model == ensemble: the stacking weights of the candidates (in the order of `models`, whose last
  /// entry is then the ensemble itself).
  std::vector<double> weights;
  /// calibration != none: the conformal offset q on the calibration scale and the coverage of the
  /// calibrated leave-one-unit-out intervals (the uncalibrated one is the chosen model's `coverage`).
  double calibration_offset = 0;
  double calibrated_coverage = 0;
};

namespace detail {
struct RulEstimatorState;
}

class RulEstimator {
 public:
  /// Fit everything on complete training units. @throws phm::invalid_argument on an invalid fleet
  /// (Fleet::validate), a unit shorter than the baseline, fewer than 2 units, or bad options.
  [[nodiscard]] static RulEstimator fit(const Fleet& training, const RulEstimatorOptions& options = {},
                                        const ProgressCallback& progress = {});

  /// RUL at the unit's last time. `history.features` has the columns of feature_names().
  /// @throws phm::invalid_argument naming the unit/row on invalid data.
  [[nodiscard]] RulPrediction predict(const UnitHistory& history, double level) const;
  /// predict() at every time of the history, each using only the rows up to that time.
  [[nodiscard]] std::vector<RulPrediction> predict_all_times(const UnitHistory& history, double level) const;

  /// {"format": "phm.rul", "version": 1, ...}: everything predict needs.
  [[nodiscard]] nlohmann::json to_json() const;
  /// @throws phm::invalid_argument naming the key on a malformed document.
  [[nodiscard]] static RulEstimator from_json(const nlohmann::json& doc);

  [[nodiscard]] const std::vector<std::string>& feature_names() const;
  /// The leave-one-unit-out selection report (when model == automatic).
  [[nodiscard]] const LooReport& selection_report() const;
  /// The model kind in use.
  [[nodiscard]] ModelKind model() const;
  /// The smoothed indicator of every row of `history` (causal), for figures.
  [[nodiscard]] Vector indicator(const UnitHistory& history) const;
  /// Point failure threshold on the indicator scale.
  [[nodiscard]] double threshold() const;

 private:
  explicit RulEstimator(std::shared_ptr<const detail::RulEstimatorState> state) : state_(std::move(state)) {}
  std::shared_ptr<const detail::RulEstimatorState> state_;
};

/// "automatic", "exponential", "linear", "particle_filter", "similarity", "weibull".
[[nodiscard]] std::string_view to_string(ModelKind kind) noexcept;
[[nodiscard]] ModelKind model_kind_from_string(std::string_view text);
/// "fused", "mahalanobis", "gmm_nll", "feature".
[[nodiscard]] std::string_view to_string(IndicatorKind kind) noexcept;
[[nodiscard]] IndicatorKind indicator_kind_from_string(std::string_view text);
/// "phm2012", "rmse".
[[nodiscard]] std::string_view to_string(SelectionMetric metric) noexcept;
[[nodiscard]] SelectionMetric selection_metric_from_string(std::string_view text);
/// "none", "additive", "log".
[[nodiscard]] std::string_view to_string(CalibrationKind kind) noexcept;
[[nodiscard]] CalibrationKind calibration_kind_from_string(std::string_view text);
/// "none", "moving_median", "ewma".
[[nodiscard]] std::string_view to_string(SmoothingKind kind) noexcept;
[[nodiscard]] SmoothingKind smoothing_kind_from_string(std::string_view text);

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_RUL_ESTIMATOR_HPP
