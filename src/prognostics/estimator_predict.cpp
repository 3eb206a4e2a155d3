// phm::prognostics::RulEstimator: the indicator of a unit, predictions, leave-one-unit-out.
#include "estimator_state.hpp"

#include <phm/prognostics/metrics.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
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
RulDistribution predict_model(const Model& model, const RulEstimatorState& s, double level, Index rows,
                              Index grid = 0) {
  PredictSettings p;
  p.level = level;
  p.thresholds = s.threshold_samples;
  p.horizon = s.horizon;
  p.samples = s.options.samples;
  p.seed = derive_seed(s.options.seed, static_cast<std::uint64_t>(rows));
  p.point_quantile = s.options.point_quantile;
  p.quantile_grid = grid;
  return model.predict(p);
}

RulPrediction make_prediction(const UnitHistory& unit, Index row, const RulDistribution& d, const RulEstimatorState& s,
                              double indicator, std::string_view model) {
  RulPrediction p;
  p.unit = unit.name;
  p.time = unit.time[row];
  p.rul = d.point;
  p.lower = d.lower;
  p.upper = d.upper;
  s.calibration.apply(p.lower, p.upper);
  p.status = d.status;
  p.mean = d.mean;
  p.level = d.level;
  p.indicator = indicator;
  p.threshold = s.threshold;
  p.model = std::string(model);
  return p;
}

/// Robust z of the smoothed indicator against the unit's own baseline rows [0, rows): the healthy band.
struct HealthyBand {
  double location = 0, scale = 1;
  [[nodiscard]] double z(double value) const { return (value - location) / scale; }
};

HealthyBand healthy_band(const Vector& smoothed, Index rows) {
  const auto robust = RobustScale::fit(smoothed.head(rows));  // median, 1.4826·MAD (std, then 1, if zero)
  return {robust.location[0], robust.scale[0]};
}

RulPrediction lifetime_prediction(const RulEstimatorState& s, const UnitHistory& unit, Index row, double level,
                                  double indicator, RulStatus status) {
  WeibullModel life = s.lifetime;
  life.update(unit.time[row], 0.0);
  auto d = predict_model(life, s, level, row + 1);
  if (status != RulStatus::ok || d.status == RulStatus::ok) d.status = status;
  return make_prediction(unit, row, d, s, indicator, WeibullModel::name());
}

/// Who answers at a row: the lifetime model (no baseline yet / still healthy), the failed status, or the model.
enum class Regime { insufficient, healthy, failed, model };

std::vector<Regime> regimes(const RulEstimatorState& s, const Vector& hi, const std::vector<Index>& rows, Index ready) {
  const bool switching = s.options.onset_z > 0;
  Index onset = std::numeric_limits<Index>::max();  // latched: once the indicator left the healthy band it stays switched
  if (switching && hi.size() > ready) {
    const HealthyBand band = healthy_band(hi, ready + 1);
    for (Index i = ready + 1; i < hi.size() && onset == std::numeric_limits<Index>::max(); ++i)
      if (band.z(hi[i]) > s.options.onset_z) onset = i;
  }
  const double top = *std::max_element(s.threshold_samples.begin(), s.threshold_samples.end());
  std::vector<Regime> out;
  for (const Index row : rows) {
    if (row < ready) out.push_back(Regime::insufficient);
    else if (switching && row < onset) out.push_back(Regime::healthy);
    // Failed only when past every threshold sample: in between, the models give RUL 0 to the samples
    // already crossed, so the distribution says how likely failure already is.
    else if (hi[row] >= top) out.push_back(Regime::failed);
    else out.push_back(Regime::model);
  }
  return out;
}

/// The distributions of one model (a copy of the fitted prior, updated with the unit's rows) at `rows`.
std::vector<RulDistribution> model_distributions(const AnyModel& any, const RulEstimatorState& s, const UnitHistory& unit,
                                                 const Vector& hi, const std::vector<Index>& rows, double level,
                                                 Index grid) {
  std::vector<RulDistribution> out;
  std::visit(
      [&](auto model) {
        model.reset();
        Index fed = 0;
        for (const Index row : rows) {
          for (; fed <= row; ++fed) model.update(unit.time[fed], hi[fed]);
          out.push_back(predict_model(model, s, level, row + 1, grid));
        }
      },
      any);
  return out;
}

std::string_view model_name(const AnyModel& any) {
  return std::visit([](const auto& m) { return std::string_view(m.name()); }, any);
}

}  // namespace

std::vector<RulPrediction> predict_rows(const RulEstimatorState& s, const UnitHistory& unit,
                                        const std::vector<Index>& rows, double level,
                                        std::vector<std::vector<double>>* grids) {
  constexpr const char* where = "phm::prognostics::RulEstimator::predict";
  PHM_CHECK(level > 0 && level < 1, where, "level must be in (0, 1), got ", level);
  unit.validate(static_cast<Index>(s.feature_names.size()), where);
  const Index ready = s.indicator.baseline_rows - 1;  // first row with a complete baseline
  const Vector hi = unit.rows() > ready ? s.indicator.evaluate(unit) : Vector();
  const auto regime = regimes(s, hi, rows, ready);
  std::vector<Index> model_rows;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (regime[i] == Regime::model) model_rows.push_back(rows[i]);
  const bool ensemble = s.kind == ModelKind::ensemble;
  const Index grid = ensemble || grids ? ensemble_grid : 0;
  std::vector<RulDistribution> dists;
  if (ensemble && !model_rows.empty()) {
    std::vector<std::vector<RulDistribution>> per_member;
    for (const auto& m : s.members) per_member.push_back(model_distributions(m, s, unit, hi, model_rows, level, grid));
    for (std::size_t r = 0; r < model_rows.size(); ++r) {
      std::vector<RulDistribution> at_row;
      for (const auto& pm : per_member) at_row.push_back(pm[r]);
      PredictSettings p;
      p.level = level;
      p.horizon = s.horizon;
      p.point_quantile = s.options.point_quantile;
      p.quantile_grid = grid;
      dists.push_back(mix_rul_distributions(at_row, s.weights, unit.time[model_rows[r]], p));
    }
  } else if (!model_rows.empty()) {
    dists = model_distributions(s.model, s, unit, hi, model_rows, level, grid);
  }
  const std::string_view name = ensemble ? to_string(ModelKind::ensemble) : model_name(s.model);
  std::vector<RulPrediction> out;
  if (grids) grids->assign(rows.size(), {});
  std::size_t next = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Index row = rows[i];
    switch (regime[i]) {
      case Regime::insufficient:
        out.push_back(lifetime_prediction(s, unit, row, level, std::nan(""), RulStatus::insufficient_data));
        break;
      case Regime::healthy:  // the indicator carries no information yet, the age does
        out.push_back(lifetime_prediction(s, unit, row, level, hi[row], RulStatus::ok));
        break;
      case Regime::failed: {
        RulDistribution d;
        d.level = level;
        d.status = RulStatus::already_failed;
        out.push_back(make_prediction(unit, row, d, s, hi[row], name));
        break;
      }
      case Regime::model:
        if (grids) (*grids)[i] = dists[next].quantiles;
        out.push_back(make_prediction(unit, row, dists[next++], s, hi[row], name));
        break;
    }
  }
  return out;
}

namespace {

struct FoldResult {
  std::vector<std::vector<RulPrediction>> per_model;             // candidate-major, rows of every held-out unit
  std::vector<std::vector<std::vector<double>>> grids;           // candidate-major: the model's quantile grid per row
  std::vector<double> truth;
  double horizon = infinity;  // of the fold's fit (beyond-horizon point predictions)
};

/// The held-out units of fold `fold`: every unit when leaving one out, else i ≡ fold (mod K).
std::vector<std::size_t> held_out_units(std::size_t n, std::size_t fold, const RulEstimatorOptions& options) {
  if (options.loo_folds < 2) return {fold};
  std::vector<std::size_t> held;
  for (std::size_t i = fold; i < n; i += static_cast<std::size_t>(options.loo_folds)) held.push_back(i);
  return held;
}

/// Rows at which held-out unit `index` is cut: the fixed life fractions, or seeded uniform ones.
std::vector<Index> cut_rows(const UnitHistory& held, std::size_t index, const RulEstimatorOptions& options) {
  std::vector<double> fractions = options.loo_cut_fractions;
  std::sort(fractions.begin(), fractions.end());
  if (options.loo_random_cuts > 0) {
    const double lo = fractions.front(), hi = fractions.back();
    Rng rng(derive_seed(derive_seed(options.seed, 0x6c6f6fULL), static_cast<std::uint64_t>(index)));
    fractions.clear();
    for (Index c = 0; c < options.loo_random_cuts; ++c) fractions.push_back(lo + (hi - lo) * uniform01(rng));
    std::sort(fractions.begin(), fractions.end());
  }
  std::vector<Index> rows;
  const double life = held.last_time();
  for (const double f : fractions) {
    Index row = 0;
    while (row + 2 < held.rows() && held.time[row] < f * life) ++row;
    rows.push_back(row);
  }
  return rows;
}

FoldResult run_fold(const Fleet& training, std::size_t fold, const RulEstimatorOptions& options,
                    const std::vector<ModelKind>& candidates, bool keep_grids) {
  const auto held = held_out_units(training.units.size(), fold, options);
  Fleet rest{training.feature_names, {}};
  for (std::size_t i = 0; i < training.units.size(); ++i)
    if (std::find(held.begin(), held.end(), i) == held.end()) rest.units.push_back(training.units[i]);
  auto state = fit_common(rest, options);
  const auto tracks = training_tracks(state.indicator, rest);
  FoldResult result;
  result.horizon = state.horizon;
  std::vector<std::vector<Index>> rows;
  for (const auto h : held) {
    const auto& unit = training.units[h];
    rows.push_back(cut_rows(unit, h, options));
    for (const Index r : rows.back()) result.truth.push_back(unit.last_time() - unit.time[r]);
  }
  for (const auto kind : candidates) {
    state.kind = kind;
    state.model = fit_model(kind, tracks, options);
    auto& predictions = result.per_model.emplace_back();
    auto& grids = result.grids.emplace_back();
    for (std::size_t k = 0; k < held.size(); ++k) {
      std::vector<std::vector<double>> g;
      const auto p = predict_rows(state, training.units[held[k]], rows[k], options.level, keep_grids ? &g : nullptr);
      predictions.insert(predictions.end(), p.begin(), p.end());
      g.resize(p.size());
      grids.insert(grids.end(), g.begin(), g.end());
    }
  }
  return result;
}

void score_rows(LooModelScore& s, double level, SelectionMetric metric) {
  const auto n = static_cast<Index>(s.true_rul.size());
  const Eigen::Map<const Vector> truth(s.true_rul.data(), n), pred(s.predicted_rul.data(), n);
  if (metric == SelectionMetric::rmse) {
    const double mean = truth.mean();
    s.score = 1.0 - std::sqrt((pred - truth).squaredNorm() / static_cast<double>(n)) / (mean > 0 ? mean : 1.0);
  } else {
    s.score = phm2012_score(pred, truth);
  }
  s.coverage = interval_coverage(Eigen::Map<const Vector>(s.lower.data(), n), Eigen::Map<const Vector>(s.upper.data(), n),
                                 truth);
  s.criterion = s.score - std::max(0.0, level - s.coverage);
}

void push_row(LooModelScore& s, const RulPrediction& p, double truth) {
  s.units.push_back(p.unit);
  s.cut_time.push_back(p.time);
  s.true_rul.push_back(truth);
  s.predicted_rul.push_back(p.rul);
  s.lower.push_back(p.lower);
  s.upper.push_back(p.upper);
}

LooModelScore score_model(const std::vector<FoldResult>& folds, std::size_t m, ModelKind kind,
                          const RulEstimatorOptions& options) {
  LooModelScore s;
  s.model = std::string(to_string(kind));
  for (const auto& f : folds)
    for (std::size_t i = 0; i < f.truth.size(); ++i) push_row(s, f.per_model[m][i], f.truth[i]);
  score_rows(s, options.level, options.selection_metric);
  return s;
}

/// Stacking weights from every row where all candidates predicted with their model (not the lifetime model).
std::vector<double> fold_stacking_weights(const std::vector<FoldResult>& folds, std::size_t models, double bandwidth) {
  std::vector<std::vector<double>> rows;
  for (const auto& f : folds)
    for (std::size_t i = 0; i < f.truth.size(); ++i) {
      std::vector<double> row;
      for (std::size_t m = 0; m < models && !f.grids[m][i].empty(); ++m)
        row.push_back(grid_density(f.grids[m][i], f.truth[i], bandwidth));
      if (row.size() == models) rows.push_back(std::move(row));
    }
  if (rows.empty()) return std::vector<double>(models, 1.0 / static_cast<double>(models));
  Matrix density(static_cast<Index>(rows.size()), static_cast<Index>(models));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t m = 0; m < models; ++m) density(static_cast<Index>(i), static_cast<Index>(m)) = rows[i][m];
  return stacking_weights(density);
}

/// The ensemble's leave-one-unit-out rows: the weighted mixture of the candidates' grids (rows answered by the
/// lifetime model or the failed status are the same for every candidate and are copied).
LooModelScore score_ensemble(const std::vector<FoldResult>& folds, const std::vector<double>& weights,
                             const RulEstimatorOptions& options) {
  LooModelScore s;
  s.model = std::string(to_string(ModelKind::ensemble));
  PredictSettings p;
  p.level = options.level;
  p.point_quantile = options.point_quantile;
  for (const auto& f : folds)
    for (std::size_t i = 0; i < f.truth.size(); ++i) {
      RulPrediction row = f.per_model.front()[i];
      std::vector<RulDistribution> members(f.per_model.size());
      bool mixable = true;
      for (std::size_t m = 0; m < members.size(); ++m) {
        members[m].quantiles = f.grids[m][i];
        mixable = mixable && !members[m].quantiles.empty();
      }
      if (mixable) {
        p.horizon = f.horizon;
        const auto d = mix_rul_distributions(members, weights, row.time, p);
        row.rul = d.point;
        row.lower = d.lower;
        row.upper = d.upper;
        row.model = s.model;
      }
      push_row(s, row, f.truth[i]);
    }
  score_rows(s, options.level, options.selection_metric);
  return s;
}

}  // namespace

double stacking_bandwidth(const Fleet& training) {
  std::vector<double> lives;
  for (const auto& u : training.units) lives.push_back(u.last_time());
  const double h = 0.05 * robust_median(lives);
  return h > 0 ? h : 1.0;
}

LooReport leave_one_unit_out(const Fleet& training, const RulEstimatorOptions& options,
                             const std::vector<ModelKind>& candidates, bool ensemble, const ProgressCallback& progress) {
  const std::size_t n = options.loo_folds >= 2 ? std::min<std::size_t>(static_cast<std::size_t>(options.loo_folds),
                                                                        training.units.size())
                                               : training.units.size();
  std::vector<FoldResult> folds(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t f = next++; f < n; f = next++) try {
        folds[f] = run_fold(training, f, options, candidates, ensemble);
      } catch (...) {
        errors[f] = std::current_exception();
      }
  };
  unsigned threads = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = std::min<unsigned>(threads, static_cast<unsigned>(n));
  if (threads <= 1) {
    for (std::size_t f = 0; f < n; ++f) {
      folds[f] = run_fold(training, f, options, candidates, ensemble);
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
    report.models.push_back(score_model(folds, m, candidates[m], options));
  if (ensemble) {
    report.weights = fold_stacking_weights(folds, candidates.size(), stacking_bandwidth(training));
    report.models.push_back(score_ensemble(folds, report.weights, options));
  }
  return report;
}

}  // namespace phm::prognostics::detail
