// phm::prognostics::RulEstimator: the indicator of a unit, predictions, leave-one-unit-out.
#include "estimator_state.hpp"

#include <phm/prognostics/metrics.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace phm::prognostics::detail {

Matrix IndicatorState::standardized(const UnitHistory& unit) const {
  auto scale = RobustScale::fit(unit.features.topRows(baseline_rows));
  if (fleet_scale.size() > 0) scale.scale = fleet_scale;
  return scale.transform(unit.features);
}

Vector IndicatorState::evaluate(const UnitHistory& unit) const {
  Vector raw;
  switch (kind) {
    case IndicatorKind::fused: raw = standardized(unit) * weights; break;
    case IndicatorKind::mahalanobis:
    case IndicatorKind::gmm_nll: raw = health->evaluate(standardized(unit)); break;
    case IndicatorKind::feature: raw = unit.features.col(feature_column); break;
  }
  return smooth(raw, smoothing);
}

namespace {

template <class Model>
RulDistribution predict_model(const Model& model, const RulEstimatorState& s, double level, Index rows) {
  PredictSettings p;
  p.level = level;
  p.thresholds = s.threshold_samples;
  p.horizon = s.horizon;
  p.samples = s.options.samples;
  p.seed = derive_seed(s.options.seed, static_cast<std::uint64_t>(rows));
  return model.predict(p);
}

RulPrediction make_prediction(const UnitHistory& unit, Index row, const RulDistribution& d, const RulEstimatorState& s,
                              double indicator, std::string_view model) {
  RulPrediction p;
  p.unit = unit.name;
  p.time = unit.time[row];
  p.rul = d.median;
  p.lower = d.lower;
  p.upper = d.upper;
  p.status = d.status;
  p.mean = d.mean;
  p.level = d.level;
  p.indicator = indicator;
  p.threshold = s.threshold;
  p.model = std::string(model);
  return p;
}

}  // namespace

std::vector<RulPrediction> predict_rows(const RulEstimatorState& s, const UnitHistory& unit,
                                        const std::vector<Index>& rows, double level) {
  constexpr const char* where = "phm::prognostics::RulEstimator::predict";
  PHM_CHECK(level > 0 && level < 1, where, "level must be in (0, 1), got ", level);
  unit.validate(static_cast<Index>(s.feature_names.size()), where);
  const Index ready = s.indicator.baseline_rows - 1;  // first row with a complete baseline
  const Vector hi = unit.rows() > ready ? s.indicator.evaluate(unit) : Vector();
  std::vector<RulPrediction> out;
  std::visit(
      [&](auto model) {  // a copy: the fitted prior, updated with this unit's rows
        model.reset();
        Index fed = 0;
        for (const Index row : rows) {
          if (row < ready) {
            WeibullModel life = s.lifetime;
            life.update(unit.time[row], 0.0);
            auto d = predict_model(life, s, level, row + 1);
            d.status = RulStatus::insufficient_data;
            out.push_back(make_prediction(unit, row, d, s, std::nan(""), WeibullModel::name()));
            continue;
          }
          for (; fed <= row; ++fed) model.update(unit.time[fed], hi[fed]);
          // Failed only when past every threshold sample: in between, the models give RUL 0 to the
          // samples already crossed, so the distribution says how likely failure already is.
          if (hi[row] >= *std::max_element(s.threshold_samples.begin(), s.threshold_samples.end())) {
            RulDistribution d;
            d.level = level;
            d.status = RulStatus::already_failed;
            out.push_back(make_prediction(unit, row, d, s, hi[row], model.name()));
            continue;
          }
          out.push_back(make_prediction(unit, row, predict_model(model, s, level, row + 1), s, hi[row], model.name()));
        }
      },
      s.model);
  return out;
}

namespace {

struct FoldResult {
  std::vector<std::vector<RulPrediction>> per_model;  // candidate-major
  std::vector<double> truth;
};

FoldResult run_fold(const Fleet& training, std::size_t fold, const RulEstimatorOptions& options,
                    const std::vector<ModelKind>& candidates) {
  const Fleet rest = training.without_unit(fold);
  const UnitHistory& held = training.units[fold];
  auto state = fit_common(rest, options);
  const auto tracks = training_tracks(state.indicator, rest);
  std::vector<Index> rows;
  FoldResult result;
  const double life = held.last_time();
  std::vector<double> fractions = options.loo_cut_fractions;
  std::sort(fractions.begin(), fractions.end());
  for (const double f : fractions) {
    Index row = 0;
    while (row + 2 < held.rows() && held.time[row] < f * life) ++row;
    rows.push_back(row);
    result.truth.push_back(life - held.time[row]);
  }
  for (const auto kind : candidates) {
    state.kind = kind;
    state.model = fit_model(kind, tracks, options);
    result.per_model.push_back(predict_rows(state, held, rows, options.level));
  }
  return result;
}

LooModelScore score_model(const std::vector<FoldResult>& folds, std::size_t m, ModelKind kind, double level) {
  LooModelScore s;
  s.model = std::string(to_string(kind));
  for (const auto& f : folds)
    for (std::size_t i = 0; i < f.truth.size(); ++i) {
      const auto& p = f.per_model[m][i];
      s.units.push_back(p.unit);
      s.cut_time.push_back(p.time);
      s.true_rul.push_back(f.truth[i]);
      s.predicted_rul.push_back(p.rul);
      s.lower.push_back(p.lower);
      s.upper.push_back(p.upper);
    }
  const auto n = static_cast<Index>(s.true_rul.size());
  const Eigen::Map<const Vector> truth(s.true_rul.data(), n), pred(s.predicted_rul.data(), n);
  s.score = phm2012_score(pred, truth);
  s.coverage = interval_coverage(Eigen::Map<const Vector>(s.lower.data(), n), Eigen::Map<const Vector>(s.upper.data(), n),
                                 truth);
  s.criterion = s.score - std::max(0.0, level - s.coverage);
  return s;
}

}  // namespace

LooReport leave_one_unit_out(const Fleet& training, const RulEstimatorOptions& options,
                             const std::vector<ModelKind>& candidates, const ProgressCallback& progress) {
  const std::size_t n = training.units.size();
  std::vector<FoldResult> folds(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t f = next++; f < n; f = next++) try {
        folds[f] = run_fold(training, f, options, candidates);
      } catch (...) {
        errors[f] = std::current_exception();
      }
  };
  unsigned threads = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = std::min<unsigned>(threads, static_cast<unsigned>(n));
  if (threads <= 1) {
    for (std::size_t f = 0; f < n; ++f) {
      folds[f] = run_fold(training, f, options, candidates);
      if (progress) progress("rul.loo", f + 1, n);
    }
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (progress) progress("rul.loo", n, n);
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  LooReport report;
  for (std::size_t m = 0; m < candidates.size(); ++m)
    report.models.push_back(score_model(folds, m, candidates[m], options.level));
  return report;
}

}  // namespace phm::prognostics::detail
