// Definitions of the templates declared in phm/health/indicator.hpp (included from there).
#ifndef PHM_HEALTH_INDICATOR_IMPL_HPP
#define PHM_HEALTH_INDICATOR_IMPL_HPP

#include <phm/health/indicator.hpp>

namespace phm::health {

template <IndicatorModel H>
Vector IndicatorAdapter<H>::evaluate(const Eigen::Ref<const Matrix>& X) const {
  // prepare() validates (no scaler is held here: H standardises itself if it wants to).
  const Matrix checked = prepare(X, "phm::health::IndicatorAdapter::evaluate");
  Vector hi = indicator_.evaluate(checked);
  PHM_CHECK(hi.size() == X.rows(), "phm::health::IndicatorAdapter::evaluate", "indicator \"", name_, "\" returned ",
            hi.size(), " values for ", X.rows(), " rows");
  return hi;
}

template <IndicatorModel H>
std::unique_ptr<HealthIndicator> make_indicator(H indicator) {
  if constexpr (std::is_base_of_v<HealthIndicator, H>) {
    return std::make_unique<H>(std::move(indicator));
  } else {
    return std::make_unique<IndicatorAdapter<H>>(std::move(indicator));
  }
}

template <IndicatorModel H>
void register_indicator(const std::string& format) {
  register_indicator_format(format, [](const nlohmann::json& doc) { return make_indicator(H::from_json(doc)); });
}

}  // namespace phm::health

#endif  // PHM_HEALTH_INDICATOR_IMPL_HPP
