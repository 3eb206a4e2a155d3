// phm::prognostics::RulEstimator: the "phm.rul" version 1 JSON document.
#include "estimator_state.hpp"
#include "json_util.hpp"

namespace phm::prognostics::detail {

namespace {

constexpr const char* where = "phm::prognostics::RulEstimator::from_json";
using json = nlohmann::json;

json indicator_to_json(const IndicatorState& ind) {
  json j{{"kind", to_string(ind.kind)},
         {"baseline_rows", ind.baseline_rows},
         {"smoothing",
          {{"kind", to_string(ind.smoothing.kind)}, {"window", ind.smoothing.window}, {"ewma_alpha", ind.smoothing.ewma_alpha}}},
         {"quality",
          {{"monotonicity", ind.quality.monotonicity},
           {"trendability", ind.quality.trendability},
           {"prognosability", ind.quality.prognosability}}}};
  if (ind.fleet_scale.size() > 0) j["fleet_scale"] = vector_to_json(ind.fleet_scale);
  if (ind.kind == IndicatorKind::fused) j["weights"] = vector_to_json(ind.weights);
  if (ind.health) j["health"] = ind.health->to_json();
  if (ind.kind == IndicatorKind::feature) j["feature"] = ind.feature_name;
  return j;
}

IndicatorState indicator_from_json(const json& j, const std::vector<std::string>& features) {
  IndicatorState ind;
  ind.kind = indicator_kind_from_string(member(j, "kind", where).get<std::string>());
  ind.baseline_rows = static_cast<Index>(read_number(j, "baseline_rows", where));
  PHM_CHECK(ind.baseline_rows >= 1, where, "indicator.baseline_rows must be >= 1");
  const auto& sm = member(j, "smoothing", where);
  ind.smoothing.kind = smoothing_kind_from_string(member(sm, "kind", where).get<std::string>());
  ind.smoothing.window = static_cast<Index>(read_number(sm, "window", where));
  ind.smoothing.ewma_alpha = read_number(sm, "ewma_alpha", where);
  const auto& q = member(j, "quality", where);
  ind.quality.monotonicity = read_number(q, "monotonicity", where);
  ind.quality.trendability = read_number(q, "trendability", where);
  ind.quality.prognosability = read_number(q, "prognosability", where);
  if (j.contains("fleet_scale")) {
    ind.fleet_scale = read_vector(j, "fleet_scale", where);
    PHM_CHECK(ind.fleet_scale.size() == static_cast<Index>(features.size()) && (ind.fleet_scale.array() > 0).all(), where,
              "indicator.fleet_scale needs one positive entry per feature");
  }
  if (ind.kind == IndicatorKind::fused) {
    ind.weights = read_vector(j, "weights", where);
    PHM_CHECK(ind.weights.size() == static_cast<Index>(features.size()), where, "indicator.weights has ",
              ind.weights.size(), " entries for ", features.size(), " features");
  } else if (ind.kind == IndicatorKind::feature) {
    ind.feature_name = member(j, "feature", where).get<std::string>();
    ind.feature_column = match_features({ind.feature_name}, features, where).front();
  } else {
    ind.health = health::indicator_from_json(member(j, "health", where));
    PHM_CHECK(ind.health->n_features() == static_cast<Index>(features.size()), where, "indicator.health expects ",
              ind.health->n_features(), " features, the model lists ", features.size());
  }
  return ind;
}

AnyModel model_from_json(ModelKind kind, const json& j) {
  switch (kind) {
    case ModelKind::exponential: return ExponentialDegradationModel::from_json(j);
    case ModelKind::linear: return LinearDegradationModel::from_json(j);
    case ModelKind::particle_filter: return ParticleFilterModel::from_json(j);
    case ModelKind::similarity: return SimilarityModel::from_json(j);
    case ModelKind::weibull: return WeibullModel::from_json(j);
    case ModelKind::automatic:
    case ModelKind::ensemble: break;
  }
  ::phm::detail::raise<invalid_argument>(where, ": model.kind 'automatic' is not a fitted model");
}

json numbers_to_json(const std::vector<double>& v) {
  return vector_to_json(Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size())));
}

// Every number column goes through vector_to_json: a bound that does not cross (+inf) must become the
// string "inf", not JSON null (nlohmann writes a non-finite double as null, which the reader refuses).
json report_to_json(const LooReport& r) {
  auto models = json::array();
  for (const auto& m : r.models)
    models.push_back({{"model", m.model}, {"score", number_to_json(m.score)}, {"coverage", m.coverage},
                      {"criterion", number_to_json(m.criterion)}, {"unit", m.units},
                      {"cut_time", numbers_to_json(m.cut_time)}, {"true_rul", numbers_to_json(m.true_rul)},
                      {"predicted_rul", numbers_to_json(m.predicted_rul)}, {"lower", numbers_to_json(m.lower)},
                      {"upper", numbers_to_json(m.upper)}});
  json out{{"chosen", r.chosen}, {"models", models}};
  if (!r.weights.empty()) out["weights"] = r.weights;
  if (r.calibrated_coverage > 0) {
    out["calibration_offset"] = number_to_json(r.calibration_offset);
    out["calibrated_coverage"] = r.calibrated_coverage;
  }
  return out;
}

LooReport report_from_json(const json& j) {
  LooReport r;
  r.chosen = member(j, "chosen", where).get<std::string>();
  for (const auto& m : member(j, "models", where)) {
    LooModelScore s;
    s.model = member(m, "model", where).get<std::string>();
    s.score = read_number(m, "score", where);
    s.coverage = read_number(m, "coverage", where);
    s.criterion = read_number(m, "criterion", where);
    s.units = member(m, "unit", where).get<std::vector<std::string>>();
    s.cut_time = to_std(read_vector(m, "cut_time", where));
    s.true_rul = to_std(read_vector(m, "true_rul", where));
    s.predicted_rul = to_std(read_vector(m, "predicted_rul", where));
    s.lower = to_std(read_vector(m, "lower", where));
    s.upper = to_std(read_vector(m, "upper", where));
    r.models.push_back(std::move(s));
  }
  if (j.contains("weights")) r.weights = to_std(read_vector(j, "weights", where));
  if (j.contains("calibrated_coverage")) {
    r.calibration_offset = read_number(j, "calibration_offset", where);
    r.calibrated_coverage = read_number(j, "calibrated_coverage", where);
  }
  return r;
}

json model_to_json(const RulEstimatorState& s) {
  if (s.kind != ModelKind::ensemble)
    return {{"kind", to_string(s.kind)}, {"parameters", std::visit([](const auto& m) { return m.to_json(); }, s.model)}};
  auto members = json::array();
  for (std::size_t m = 0; m < s.members.size(); ++m)
    members.push_back({{"kind", to_string(s.member_kinds[m])},
                       {"weight", s.weights[m]},
                       {"parameters", std::visit([](const auto& x) { return x.to_json(); }, s.members[m])}});
  return {{"kind", "ensemble"}, {"parameters", {{"members", members}}}};
}

void model_from_json(RulEstimatorState& s, const json& m) {
  s.kind = model_kind_from_string(member(m, "kind", where).get<std::string>());
  s.options.model = s.kind;
  const auto& parameters = member(m, "parameters", where);
  if (s.kind != ModelKind::ensemble) {
    s.model = model_from_json(s.kind, parameters);
    return;
  }
  for (const auto& e : member(parameters, "members", where)) {
    s.member_kinds.push_back(model_kind_from_string(member(e, "kind", where).get<std::string>()));
    s.weights.push_back(read_number(e, "weight", where));
    PHM_CHECK(s.weights.back() >= 0, where, "model.parameters.members: a weight is negative");
    s.members.push_back(model_from_json(s.member_kinds.back(), member(e, "parameters", where)));
  }
  PHM_CHECK(!s.members.empty(), where, "model.parameters.members is empty");
  s.model = s.members.front();
}

json calibration_to_json(const IntervalCalibration& c) {
  return {{"kind", to_string(c.kind)}, {"offset", number_to_json(c.offset)}, {"shift", c.shift}};
}

IntervalCalibration calibration_from_json(const json& j) {
  IntervalCalibration c;
  c.kind = calibration_kind_from_string(member(j, "kind", where).get<std::string>());
  c.offset = read_number(j, "offset", where);
  c.shift = read_number(j, "shift", where);
  PHM_CHECK(c.kind != CalibrationKind::log || c.shift > 0, where, "calibration.shift must be > 0 on the log scale");
  return c;
}

}  // namespace

json state_to_json(const RulEstimatorState& s) {
  const auto& o = s.options;
  return {{"format", "phm.rul"},
          {"version", 1},
          {"feature_names", s.feature_names},
          {"options",
           {{"level", o.level},
            {"samples", o.samples},
            {"seed", o.seed},
            {"horizon_factor", o.horizon_factor},
            {"point_quantile", o.point_quantile},
            {"onset_z", o.onset_z}}},
          {"indicator", indicator_to_json(s.indicator)},
          {"threshold", {{"value", s.threshold}, {"samples", s.threshold_samples}, {"learned", o.threshold.learned}}},
          {"horizon", s.horizon},
          {"model", model_to_json(s)},
          {"calibration", calibration_to_json(s.calibration)},
          {"lifetime", s.lifetime.to_json()},
          {"selection", report_to_json(s.report)}};
}

RulEstimatorState state_from_json(const json& doc) {
  PHM_CHECK(doc.is_object() && doc.value("format", "") == "phm.rul", where, "expected \"format\": \"phm.rul\"");
  PHM_CHECK(doc.value("version", 0) == 1, where, "unsupported version ", doc.value("version", 0), " (expected 1)");
  RulEstimatorState s;
  s.feature_names = member(doc, "feature_names", where).get<std::vector<std::string>>();
  PHM_CHECK(!s.feature_names.empty(), where, "feature_names is empty");
  const auto& o = member(doc, "options", where);
  s.options.level = read_number(o, "level", where);
  s.options.samples = static_cast<Index>(read_number(o, "samples", where));
  PHM_CHECK(s.options.samples >= 10, where, "options.samples must be >= 10");
  s.options.seed = member(o, "seed", where).get<std::uint64_t>();
  s.options.horizon_factor = read_number(o, "horizon_factor", where);
  // Absent in documents written before the option existed: those reported the median.
  s.options.point_quantile = o.contains("point_quantile") ? read_number(o, "point_quantile", where) : 0.5;
  PHM_CHECK(s.options.point_quantile > 0 && s.options.point_quantile < 1, where,
            "options.point_quantile must be in (0, 1), got ", s.options.point_quantile);
  s.options.onset_z = o.contains("onset_z") ? read_number(o, "onset_z", where) : 0.0;  // absent: no onset switch
  PHM_CHECK(s.options.onset_z >= 0 && std::isfinite(s.options.onset_z), where, "options.onset_z must be >= 0, got ",
            s.options.onset_z);
  s.indicator = indicator_from_json(member(doc, "indicator", where), s.feature_names);
  s.options.indicator = s.indicator.kind;
  s.options.smoothing = s.indicator.smoothing;
  const auto& t = member(doc, "threshold", where);
  s.threshold = read_number(t, "value", where);
  s.threshold_samples = to_std(read_vector(t, "samples", where));
  PHM_CHECK(!s.threshold_samples.empty(), where, "threshold.samples is empty");
  s.options.threshold.learned = member(t, "learned", where).get<bool>();
  s.horizon = read_number(doc, "horizon", where);
  model_from_json(s, member(doc, "model", where));
  if (doc.contains("calibration")) s.calibration = calibration_from_json(doc.at("calibration"));  // absent: none
  s.options.calibration = s.calibration.kind;
  s.lifetime = WeibullModel::from_json(member(doc, "lifetime", where));
  s.report = report_from_json(member(doc, "selection", where));
  return s;
}

}  // namespace phm::prognostics::detail
