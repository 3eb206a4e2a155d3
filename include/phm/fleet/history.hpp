// phm::fleet — the run-to-failure histories that the readers produce: one feature table per
// unit, rows in increasing time. Converted to prognostics::Fleet by fleet::to_prognostics().
#ifndef PHM_FLEET_HISTORY_HPP
#define PHM_FLEET_HISTORY_HPP

#include <phm/core.hpp>

#include <string>
#include <vector>

namespace phm::fleet {

/// One unit: its name (folder name or table unit id), the time of each row and the feature rows.
struct UnitFeatures {
  std::string unit;
  Vector times;   ///< strictly increasing, in the input's time unit (snapshots: index × interval)
  Matrix values;  ///< times.size() rows × names.size() features
};

/// A set of units sharing one list of feature names.
struct FeatureFleet {
  std::vector<std::string> names;   ///< feature column names (e.g. c5_rms)
  std::vector<UnitFeatures> units;  ///< in input order
};

}  // namespace phm::fleet

#endif  // PHM_FLEET_HISTORY_HPP
