// phm core: version, errors, random streams, shared types. Every module includes it.
#ifndef PHM_CORE_HPP
#define PHM_CORE_HPP

#include <phm/core/error.hpp>
#include <phm/core/label_runs.hpp>
#include <phm/core/limits.hpp>
#include <phm/core/random.hpp>
#include <phm/core/statistics.hpp>
#include <phm/core/types.hpp>
#include <phm/core/version.hpp>

#endif  // PHM_CORE_HPP
