// Internal state of phm::prognostics::RulEstimator (shared by the fit, predict and JSON sources).
#ifndef PHM_SRC_PROGNOSTICS_ESTIMATOR_STATE_HPP
#define PHM_SRC_PROGNOSTICS_ESTIMATOR_STATE_HPP

#include <phm/health/indicator.hpp>
#include <phm/prognostics/degradation.hpp>
#include <phm/prognostics/ensemble.hpp>
#include <phm/prognostics/indicator.hpp>
#include <phm/prognostics/particle_filter.hpp>
#include <phm/prognostics/rul_estimator.hpp>
#include <phm/prognostics/similarity.hpp>
#include <phm/prognostics/weibull.hpp>

#include <memory>
#include <variant>

namespace phm::prognostics::detail {

using AnyModel = std::variant<ExponentialDegradationModel, LinearDegradationModel, ParticleFilterModel, SimilarityModel,
                              WeibullModel>;

/// Everything that turns a unit's feature rows into its smoothed indicator.
struct IndicatorState {
  IndicatorKind kind = IndicatorKind::fused;
  Index baseline_rows = 5;
  SmoothingOptions smoothing{};
  Vector weights;                                     // fused
  std::shared_ptr<const health::HealthIndicator> health;  // mahalanobis / gmm_nll on the standardised features
  Vector fleet_scale;                                 // empty: per-unit baseline scales
  Index feature_column = -1;                          // feature
  std::string feature_name;                           // feature
  IndicatorQuality quality{};                         // of the training units (fused: what was maximised)

  /// Baseline-standardised features of the unit (robust median/MAD on its first baseline_rows rows).
  [[nodiscard]] Matrix standardized(const UnitHistory& unit) const;
  /// Smoothed indicator of every row. @pre unit.rows() >= baseline_rows.
  [[nodiscard]] Vector evaluate(const UnitHistory& unit) const;
};

struct RulEstimatorState {
  RulEstimatorOptions options;
  std::vector<std::string> feature_names;
  IndicatorState indicator;
  double threshold = 0;
  std::vector<double> threshold_samples;
  double horizon = 0;
  ModelKind kind = ModelKind::exponential;
  AnyModel model;                       // the model (kind != ensemble)
  std::vector<ModelKind> member_kinds;  // kind == ensemble: the members, their fits and stacking weights
  std::vector<AnyModel> members;
  std::vector<double> weights;
  IntervalCalibration calibration;      // applied to every reported interval
  WeibullModel lifetime;  // the fallback for histories shorter than the baseline
  LooReport report;
};

/// Baseline rows, indicator and threshold fitted on the training fleet (no model yet).
[[nodiscard]] RulEstimatorState fit_common(const Fleet& training, const RulEstimatorOptions& options);
/// The model `kind` fitted on the training tracks of `state`.
[[nodiscard]] AnyModel fit_model(ModelKind kind, const std::vector<DegradationTrack>& tracks,
                                 const RulEstimatorOptions& options);
/// Smoothed indicator tracks of the training units.
[[nodiscard]] std::vector<DegradationTrack> training_tracks(const IndicatorState& indicator, const Fleet& training);
/// Atoms per member in the ensemble's mixture (and in the stacking densities).
inline constexpr Index ensemble_grid = 200;

/// Predictions at the given rows (ascending) of one unit, each using only rows up to it.
/// `grids` (optional): per row the model's RUL quantile grid (ensemble_grid entries) where the model
/// predicted, empty where the lifetime model or the failed status answered. Intervals are calibrated.
[[nodiscard]] std::vector<RulPrediction> predict_rows(const RulEstimatorState& state, const UnitHistory& unit,
                                                      const std::vector<Index>& rows, double level,
                                                      std::vector<std::vector<double>>* grids = nullptr);
/// Leave-one-unit-out (or K-fold) evaluation of `candidates` on the training fleet; with `ensemble`, a
/// last entry for the stacked mixture of the candidates (LooReport::weights).
[[nodiscard]] LooReport leave_one_unit_out(const Fleet& training, const RulEstimatorOptions& options,
                                           const std::vector<ModelKind>& candidates, bool ensemble,
                                           const ProgressCallback& progress);
/// Bandwidth of the stacking densities: 5 % of the median training life.
[[nodiscard]] double stacking_bandwidth(const Fleet& training);

[[nodiscard]] nlohmann::json state_to_json(const RulEstimatorState& state);
[[nodiscard]] RulEstimatorState state_from_json(const nlohmann::json& doc);

}  // namespace phm::prognostics::detail

#endif  // PHM_SRC_PROGNOSTICS_ESTIMATOR_STATE_HPP
