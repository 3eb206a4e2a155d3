// phm::prognostics — remaining useful life: run-to-failure fleets, health indicators, degradation
// models, the RulEstimator, and RUL metrics (RMSE, MAE, bias, PHM08, PHM 2012 score, α-λ accuracy,
// prognostic horizon, RA, CRA, monotonicity, interval coverage). See docs/prognostics.md.
#ifndef PHM_PROGNOSTICS_HPP
#define PHM_PROGNOSTICS_HPP

#include <phm/prognostics/degradation.hpp>
#include <phm/prognostics/ensemble.hpp>
#include <phm/prognostics/fleet.hpp>
#include <phm/prognostics/indicator.hpp>
#include <phm/prognostics/metrics.hpp>
#include <phm/prognostics/particle_filter.hpp>
#include <phm/prognostics/rul_distribution.hpp>
#include <phm/prognostics/rul_estimator.hpp>
#include <phm/prognostics/similarity.hpp>
#include <phm/prognostics/weibull.hpp>

#endif  // PHM_PROGNOSTICS_HPP
