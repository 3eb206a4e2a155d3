// phm::prognostics::RulEstimator: fitting the indicator, the threshold and the models.
#include "estimator_state.hpp"

#include <algorithm>
#include <cmath>

namespace phm::prognostics::detail {

namespace {

constexpr const char* fit_where = "phm::prognostics::RulEstimator::fit";

Index baseline_rows(const Fleet& training, const BaselineOptions& b) {
  Index shortest = training.units.front().rows();
  std::vector<double> rows;
  for (const auto& u : training.units) {
    shortest = std::min(shortest, u.rows());
    rows.push_back(static_cast<double>(u.rows()));
  }
  PHM_CHECK(b.rows >= 0 && b.min_rows >= 1 && b.fraction > 0 && b.fraction < 1, fit_where,
            "baseline: rows must be >= 0, min_rows >= 1 and fraction in (0, 1) (got ", b.rows, ", ", b.min_rows, ", ",
            b.fraction, ")");
  const Index n = b.rows > 0 ? b.rows
                             : std::max(b.min_rows, static_cast<Index>(std::lround(b.fraction * robust_median(rows))));
  for (const auto& u : training.units)
    PHM_CHECK(u.rows() >= n + 2, fit_where, "unit '", u.name, "' has ", u.rows(), " rows; the baseline needs ", n,
              " + 2");
  return n;
}

void fit_fleet_scale(IndicatorState& ind, const Fleet& training) {
  const Index d = training.units.front().features.cols();
  ind.fleet_scale.resize(d);
  for (Index j = 0; j < d; ++j) {
    std::vector<double> scales;
    for (const auto& u : training.units) scales.push_back(RobustScale::fit(u.features.topRows(ind.baseline_rows)).scale[j]);
    ind.fleet_scale[j] = robust_median(scales);
  }
}

void fit_indicator(IndicatorState& ind, const Fleet& training, const RulEstimatorOptions& options) {
  if (options.baseline.fleet_scale) fit_fleet_scale(ind, training);
  std::vector<Vector> times;
  std::vector<Matrix> z;
  for (const auto& u : training.units) {
    times.push_back(u.time);
    z.push_back(ind.standardized(u));
  }
  if (ind.kind == IndicatorKind::fused) {
    const auto fused = learn_fused_weights(times, z, {.smoothing = options.smoothing});
    ind.weights = fused.weights;
    return;
  }
  if (ind.kind == IndicatorKind::feature) return;
  Matrix pooled(static_cast<Index>(z.size()) * ind.baseline_rows, z.front().cols());
  for (std::size_t k = 0; k < z.size(); ++k)
    pooled.middleRows(static_cast<Index>(k) * ind.baseline_rows, ind.baseline_rows) = z[k].topRows(ind.baseline_rows);
  if (ind.kind == IndicatorKind::mahalanobis) {
    ind.health = std::make_shared<health::MahalanobisIndicator>(
        health::MahalanobisIndicator::fit(pooled, {.standardize = false}));
  } else {
    health::GmmNllOptions g{.standardize = false};
    g.select.fit.seed = options.seed;
    g.select.fit.threads = 1;
    ind.health = std::make_shared<health::GmmNllIndicator>(health::GmmNllIndicator::fit(pooled, g));
  }
}

void fit_threshold(RulEstimatorState& s, const std::vector<DegradationTrack>& tracks) {
  const auto& t = s.options.threshold;
  if (!t.learned) {
    PHM_CHECK(std::isfinite(t.value), fit_where, "threshold.value must be finite for a user threshold, got ", t.value);
    s.threshold = t.value;
    s.threshold_samples = {t.value};
    return;
  }
  PHM_CHECK(t.quantile >= 0 && t.quantile <= 1, fit_where, "threshold.quantile must be in [0, 1], got ", t.quantile);
  std::vector<double> eol;
  for (const auto& tr : tracks) eol.push_back(tr.value[tr.value.size() - 1]);
  s.threshold = quantile_with_infinity(eol, t.quantile);
  s.threshold_samples = t.sample_end_of_life ? eol : std::vector<double>{s.threshold};
}

}  // namespace

std::vector<DegradationTrack> training_tracks(const IndicatorState& indicator, const Fleet& training) {
  std::vector<DegradationTrack> tracks;
  for (const auto& u : training.units) tracks.push_back({u.time, indicator.evaluate(u)});
  return tracks;
}

RulEstimatorState fit_common(const Fleet& training, const RulEstimatorOptions& options) {
  RulEstimatorState s;
  s.options = options;
  s.feature_names = training.feature_names;
  auto& ind = s.indicator;
  ind.kind = options.indicator;
  ind.smoothing = options.smoothing;
  ind.baseline_rows = baseline_rows(training, options.baseline);
  std::string feature = options.indicator_feature;
  if (!options.threshold.learned && !options.threshold.feature.empty()) {
    ind.kind = IndicatorKind::feature;  // a physical limit on a raw feature: the indicator is that feature
    feature = options.threshold.feature;
  }
  if (ind.kind == IndicatorKind::feature) {
    PHM_CHECK(!feature.empty(), fit_where, "indicator 'feature' needs indicator_feature (or threshold.feature)");
    ind.feature_name = feature;
    ind.feature_column = training.feature_index(feature);
  }
  fit_indicator(ind, training, options);
  const auto tracks = training_tracks(ind, training);
  std::vector<Vector> times, values;
  for (const auto& tr : tracks) {
    times.push_back(tr.time);
    values.push_back(tr.value);
  }
  ind.quality = indicator_quality(times, values);
  fit_threshold(s, tracks);
  double longest = 0;
  for (const auto& u : training.units) longest = std::max(longest, u.last_time());
  PHM_CHECK(options.horizon_factor >= 1, fit_where, "horizon_factor must be >= 1, got ", options.horizon_factor);
  s.horizon = options.horizon_factor * longest;
  s.lifetime = WeibullModel::fit(tracks);
  return s;
}

AnyModel fit_model(ModelKind kind, const std::vector<DegradationTrack>& tracks, const RulEstimatorOptions& options) {
  switch (kind) {
    case ModelKind::exponential: return ExponentialDegradationModel::fit(tracks);
    case ModelKind::linear: return LinearDegradationModel::fit(tracks);
    case ModelKind::particle_filter:
      return ParticleFilterModel::fit(tracks, {.particles = std::max<Index>(100, options.samples / 2), .seed = options.seed});
    case ModelKind::similarity: return SimilarityModel::fit(tracks);
    case ModelKind::weibull: return WeibullModel::fit(tracks);
    case ModelKind::automatic:
    case ModelKind::ensemble: break;
  }
  ::phm::detail::raise<invalid_argument>(fit_where, ": 'automatic' is not a model");
}

}  // namespace phm::prognostics::detail
