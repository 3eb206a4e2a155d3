// phm::prognostics::RulEstimator: the public entry points.
#include "estimator_state.hpp"

#include <algorithm>
#include <cmath>

namespace phm::prognostics {

namespace {

std::vector<ModelKind> candidates_of(const RulEstimatorOptions& options) {
  if (options.model != ModelKind::automatic && options.model != ModelKind::ensemble) return {options.model};
  if (!options.candidates.empty()) {
    for (const auto k : options.candidates)
      PHM_CHECK(k != ModelKind::automatic && k != ModelKind::ensemble, "phm::prognostics::RulEstimator::fit",
                "'automatic' and 'ensemble' cannot be candidates");
    return options.candidates;
  }
  return {ModelKind::exponential, ModelKind::linear, ModelKind::particle_filter, ModelKind::similarity,
          ModelKind::weibull};
}

void check_options(const Fleet& training, const RulEstimatorOptions& o) {
  constexpr const char* where = "phm::prognostics::RulEstimator::fit";
  training.validate();
  PHM_CHECK(training.units.size() >= 2, where, "need >= 2 training units, got ", training.units.size());
  for (const auto& u : training.units)
    PHM_CHECK(u.complete, where, "unit '", u.name, "' did not run to failure (complete = false); training needs run-to-failure units");
  PHM_CHECK(o.level > 0 && o.level < 1, where, "level must be in (0, 1), got ", o.level);
  PHM_CHECK(o.samples >= 10, where, "samples must be >= 10, got ", o.samples);
  PHM_CHECK(o.onset_z >= 0 && std::isfinite(o.onset_z), where, "onset_z must be >= 0 (0 = off), got ", o.onset_z);
  PHM_CHECK(o.point_quantile > 0 && o.point_quantile < 1, where, "point_quantile must be in (0, 1), got ", o.point_quantile);
  for (const double f : o.loo_cut_fractions)
    PHM_CHECK(f > 0 && f < 1, where, "loo_cut_fractions must lie in (0, 1), got ", f);
  PHM_CHECK(o.loo_random_cuts >= 0 && o.loo_folds >= 0 && o.loo_folds != 1, where,
            "loo_random_cuts must be >= 0 and loo_folds 0 (leave one out) or >= 2, got ", o.loo_random_cuts, ", ",
            o.loo_folds);
  if (o.model == ModelKind::automatic || o.model == ModelKind::ensemble || o.calibration != CalibrationKind::none)
    PHM_CHECK(!o.loo_cut_fractions.empty() && training.units.size() >= 3, where,
              "the leave-one-unit-out evaluation (automatic, ensemble, calibration) needs >= 3 units and at least one "
              "cut fraction");
}

}  // namespace

namespace {

/// The chosen model (or the ensemble's members) fitted on every training unit.
void fit_final_models(detail::RulEstimatorState& state, const Fleet& training, const std::vector<ModelKind>& candidates) {
  const auto tracks = detail::training_tracks(state.indicator, training);
  if (state.kind != ModelKind::ensemble) {
    state.model = detail::fit_model(state.kind, tracks, state.options);
    return;
  }
  state.member_kinds = candidates;
  state.weights = state.report.weights;
  for (const auto k : candidates) state.members.push_back(detail::fit_model(k, tracks, state.options));
  state.model = state.members.front();
}

/// Split-conformal calibration on the chosen model's leave-one-unit-out rows.
void fit_calibration(detail::RulEstimatorState& state, const Fleet& training) {
  const auto& o = state.options;
  if (o.calibration == CalibrationKind::none) return;
  const auto chosen = std::find_if(state.report.models.begin(), state.report.models.end(),
                                   [&](const auto& m) { return m.model == to_string(state.kind); });
  const auto& rows = *chosen;
  state.calibration = calibrate_intervals(rows.lower, rows.upper, rows.true_rul, o.level, o.calibration,
                                          0.2 * detail::stacking_bandwidth(training));  // 1 % of the median life
  std::size_t covered = 0;
  for (std::size_t i = 0; i < rows.true_rul.size(); ++i) {
    double lo = rows.lower[i], hi = rows.upper[i];
    state.calibration.apply(lo, hi);
    covered += rows.true_rul[i] >= lo && rows.true_rul[i] <= hi ? 1 : 0;
  }
  state.report.calibration_offset = state.calibration.offset;
  state.report.calibrated_coverage = static_cast<double>(covered) / static_cast<double>(rows.true_rul.size());
}

}  // namespace

RulEstimator RulEstimator::fit(const Fleet& training, const RulEstimatorOptions& options,
                               const ProgressCallback& progress) {
  check_options(training, options);
  const auto candidates = candidates_of(options);
  auto state = std::make_shared<detail::RulEstimatorState>(detail::fit_common(training, options));
  if (progress) progress("rul.indicator", 1, 1);
  state->kind = options.model == ModelKind::ensemble ? ModelKind::ensemble : candidates.front();
  const bool ensemble = options.model == ModelKind::ensemble;
  if (options.model == ModelKind::automatic || ensemble || options.calibration != CalibrationKind::none) {
    state->report = detail::leave_one_unit_out(training, options, candidates, ensemble, progress);
    if (options.model == ModelKind::automatic) {
      const auto best = std::max_element(state->report.models.begin(), state->report.models.end(),
                                         [](const auto& a, const auto& b) { return a.criterion < b.criterion; });
      state->kind = candidates[static_cast<std::size_t>(best - state->report.models.begin())];
    }
    state->report.chosen = std::string(to_string(state->kind));
  }
  fit_final_models(*state, training, candidates);
  fit_calibration(*state, training);
  if (progress) progress("rul.fit", 1, 1);
  return RulEstimator(std::move(state));
}

RulPrediction RulEstimator::predict(const UnitHistory& history, double level) const {
  return detail::predict_rows(*state_, history, {history.rows() - 1}, level).front();
}

std::vector<RulPrediction> RulEstimator::predict_all_times(const UnitHistory& history, double level) const {
  std::vector<Index> rows(static_cast<std::size_t>(history.rows()));
  for (Index i = 0; i < history.rows(); ++i) rows[static_cast<std::size_t>(i)] = i;
  return detail::predict_rows(*state_, history, rows, level);
}

const std::vector<std::string>& RulEstimator::feature_names() const { return state_->feature_names; }
const LooReport& RulEstimator::selection_report() const { return state_->report; }
ModelKind RulEstimator::model() const { return state_->kind; }
double RulEstimator::threshold() const { return state_->threshold; }

Vector RulEstimator::indicator(const UnitHistory& history) const {
  constexpr const char* where = "phm::prognostics::RulEstimator::indicator";
  history.validate(static_cast<Index>(state_->feature_names.size()), where);
  PHM_CHECK(history.rows() >= state_->indicator.baseline_rows, where, "unit '", history.name, "' has ", history.rows(),
            " rows; the baseline needs ", state_->indicator.baseline_rows);
  return state_->indicator.evaluate(history);
}

nlohmann::json RulEstimator::to_json() const { return detail::state_to_json(*state_); }

RulEstimator RulEstimator::from_json(const nlohmann::json& doc) {
  return RulEstimator(std::make_shared<detail::RulEstimatorState>(detail::state_from_json(doc)));
}

}  // namespace phm::prognostics
