// phm::prognostics::RulEstimator: the public entry points.
#include "estimator_state.hpp"

#include <algorithm>

namespace phm::prognostics {

namespace {

std::vector<ModelKind> candidates_of(const RulEstimatorOptions& options) {
  if (options.model != ModelKind::automatic) return {options.model};
  if (!options.candidates.empty()) {
    for (const auto k : options.candidates)
      PHM_CHECK(k != ModelKind::automatic, "phm::prognostics::RulEstimator::fit", "'automatic' cannot be a candidate");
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
  for (const double f : o.loo_cut_fractions)
    PHM_CHECK(f > 0 && f < 1, where, "loo_cut_fractions must lie in (0, 1), got ", f);
  if (o.model == ModelKind::automatic)
    PHM_CHECK(!o.loo_cut_fractions.empty() && training.units.size() >= 3, where,
              "automatic selection needs >= 3 units and at least one cut fraction");
}

}  // namespace

RulEstimator RulEstimator::fit(const Fleet& training, const RulEstimatorOptions& options,
                               const ProgressCallback& progress) {
  check_options(training, options);
  const auto candidates = candidates_of(options);
  auto state = std::make_shared<detail::RulEstimatorState>(detail::fit_common(training, options));
  if (progress) progress("rul.indicator", 1, 1);
  state->kind = candidates.front();
  if (options.model == ModelKind::automatic) {
    state->report = detail::leave_one_unit_out(training, options, candidates, progress);
    const auto best = std::max_element(state->report.models.begin(), state->report.models.end(),
                                       [](const auto& a, const auto& b) { return a.criterion < b.criterion; });
    state->kind = candidates[static_cast<std::size_t>(best - state->report.models.begin())];
    state->report.chosen = std::string(to_string(state->kind));
  }
  state->model = detail::fit_model(state->kind, detail::training_tracks(state->indicator, training), options);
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
