// phm::prognostics: names of the enumerations, as used in the "phm.rul" JSON and on the command line.
#include <phm/prognostics/rul_estimator.hpp>

#include <array>
#include <string>
#include <utility>

namespace phm::prognostics {

namespace {

template <class Enum, std::size_t N>
Enum parse(const std::array<std::pair<Enum, std::string_view>, N>& table, std::string_view text, const char* what) {
  std::string known;
  for (const auto& [value, name] : table) {
    if (name == text) return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  ::phm::detail::raise<invalid_argument>("phm::prognostics: unknown ", what, " '", text, "' (known: ", known, ")");
}

template <class Enum, std::size_t N>
std::string_view name_of(const std::array<std::pair<Enum, std::string_view>, N>& table, Enum value) noexcept {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "unknown";
}

constexpr std::array<std::pair<RulStatus, std::string_view>, 4> status_names{{
    {RulStatus::ok, "ok"},
    {RulStatus::beyond_horizon, "beyond_horizon"},
    {RulStatus::already_failed, "already_failed"},
    {RulStatus::insufficient_data, "insufficient_data"},
}};
constexpr std::array<std::pair<ModelKind, std::string_view>, 7> model_names{{
    {ModelKind::automatic, "automatic"},
    {ModelKind::exponential, "exponential"},
    {ModelKind::linear, "linear"},
    {ModelKind::particle_filter, "particle_filter"},
    {ModelKind::similarity, "similarity"},
    {ModelKind::weibull, "weibull"},
    {ModelKind::ensemble, "ensemble"},
}};
constexpr std::array<std::pair<SelectionMetric, std::string_view>, 2> metric_names{{
    {SelectionMetric::phm2012, "phm2012"},
    {SelectionMetric::rmse, "rmse"},
}};
constexpr std::array<std::pair<CalibrationKind, std::string_view>, 3> calibration_names{{
    {CalibrationKind::none, "none"},
    {CalibrationKind::additive, "additive"},
    {CalibrationKind::log, "log"},
}};
constexpr std::array<std::pair<IndicatorKind, std::string_view>, 4> indicator_names{{
    {IndicatorKind::fused, "fused"},
    {IndicatorKind::mahalanobis, "mahalanobis"},
    {IndicatorKind::gmm_nll, "gmm_nll"},
    {IndicatorKind::feature, "feature"},
}};
constexpr std::array<std::pair<SmoothingKind, std::string_view>, 3> smoothing_names{{
    {SmoothingKind::none, "none"},
    {SmoothingKind::moving_median, "moving_median"},
    {SmoothingKind::ewma, "ewma"},
}};

}  // namespace

std::string_view to_string(RulStatus status) noexcept { return name_of(status_names, status); }
RulStatus rul_status_from_string(std::string_view text) { return parse(status_names, text, "RUL status"); }
std::string_view to_string(ModelKind kind) noexcept { return name_of(model_names, kind); }
ModelKind model_kind_from_string(std::string_view text) { return parse(model_names, text, "model"); }
std::string_view to_string(SelectionMetric metric) noexcept { return name_of(metric_names, metric); }
SelectionMetric selection_metric_from_string(std::string_view text) { return parse(metric_names, text, "selection metric"); }
std::string_view to_string(CalibrationKind kind) noexcept { return name_of(calibration_names, kind); }
CalibrationKind calibration_kind_from_string(std::string_view text) { return parse(calibration_names, text, "calibration"); }
std::string_view to_string(IndicatorKind kind) noexcept { return name_of(indicator_names, kind); }
IndicatorKind indicator_kind_from_string(std::string_view text) { return parse(indicator_names, text, "indicator"); }
std::string_view to_string(SmoothingKind kind) noexcept { return name_of(smoothing_names, kind); }
SmoothingKind smoothing_kind_from_string(std::string_view text) { return parse(smoothing_names, text, "smoothing"); }

}  // namespace phm::prognostics
