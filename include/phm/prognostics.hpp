// phm::prognostics — RUL metrics: RMSE, MAE, bias, PHM08 score, α-λ accuracy, prognostic
// horizon, relative and cumulative relative accuracy, monotonicity. See docs/prognostics.md.
#ifndef PHM_PROGNOSTICS_HPP
#define PHM_PROGNOSTICS_HPP

#include <phm/prognostics/metrics.hpp>

#endif  // PHM_PROGNOSTICS_HPP
