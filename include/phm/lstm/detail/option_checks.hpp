// The option checks the optimizers share (Adam, Sgd): one message per rule, in the spirit of
// torch.optim's "Invalid learning rate: ..." refusals, so every optimizer reads alike.
#ifndef PHM_LSTM_DETAIL_OPTION_CHECKS_HPP
#define PHM_LSTM_DETAIL_OPTION_CHECKS_HPP

#include <phm/core/error.hpp>

#include <cmath>

namespace phm::lstm::detail {

/// "<name> must be finite and >= 0, got <value>" (learning rates, momenta, penalties, ε).
inline void check_finite_non_negative(const char* where, const char* name, double value) {
  PHM_CHECK(value >= 0.0 && std::isfinite(value), where, name, " must be finite and >= 0, got ", value);
}

/// "<name> must be in [0, 1), got <value>" (Adam's β1, β2: moving-average factors).
inline void check_unit_interval(const char* where, const char* name, double value) {
  PHM_CHECK(value >= 0.0 && value < 1.0, where, name, " must be in [0, 1), got ", value);
}

}  // namespace phm::lstm::detail

#endif  // PHM_LSTM_DETAIL_OPTION_CHECKS_HPP
