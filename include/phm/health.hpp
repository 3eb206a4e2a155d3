// phm::health — health indicators, references and Normalized-RUL (paper §5, Eqs. (3)–(6));
// docs/health.md.
#ifndef PHM_HEALTH_HPP
#define PHM_HEALTH_HPP

#include <phm/health/indicator.hpp>
#include <phm/health/metrics.hpp>
#include <phm/health/multimodality.hpp>
#include <phm/health/reference.hpp>

#endif  // PHM_HEALTH_HPP
