// phm::prognostics::Fleet — run-to-failure data: units, each a time-stamped history of feature
// vectors (complete histories for training, cut-short histories for prediction).
#ifndef PHM_PROGNOSTICS_FLEET_HPP
#define PHM_PROGNOSTICS_FLEET_HPP

#include <phm/core.hpp>

#include <string>
#include <vector>

namespace phm::prognostics {

/// One unit: time-stamped feature vectors. Time is the unit's AGE in the input's time unit
/// (s, cycles, ...): the unit started at age 0, so a complete unit's lifetime is time[last].
struct UnitHistory {
  std::string name;
  Vector time;       ///< strictly increasing, >= 0, in the input's time unit
  Matrix features;   ///< time.size() x feature_names.size(), one row per time
  bool complete = true;  ///< true: ran to failure, failure time = time[last]

  [[nodiscard]] Index rows() const noexcept { return time.size(); }
  /// Failure time (complete units) or the censoring age (incomplete ones): time[last].
  [[nodiscard]] double last_time() const;
  /// The first `rows` rows (a history cut short at time[rows − 1]). @throws if rows is 0 or > rows().
  [[nodiscard]] UnitHistory prefix(Index rows) const;
  /// Checks one unit against `n_features` columns; messages name the unit and the row.
  /// @throws phm::invalid_argument on size mismatch, NaN/inf, negative or non-increasing time, < 2 rows.
  void validate(Index n_features, const char* where = "phm::prognostics::UnitHistory") const;
};

/// A fleet: units sharing one list of feature names.
struct Fleet {
  std::vector<std::string> feature_names;
  std::vector<UnitHistory> units;

  /// @throws phm::invalid_argument naming the unit and row: sizes, NaN/inf, non-increasing time,
  ///         < 2 rows, duplicate unit or feature names, empty names, no units or no features.
  void validate() const;
  /// Column of `name`. @throws phm::invalid_argument naming the feature and listing the known ones.
  [[nodiscard]] Index feature_index(const std::string& name) const;
  /// The same units restricted to (and reordered as) `names`. @throws naming a missing feature.
  [[nodiscard]] Fleet select_features(const std::vector<std::string>& names) const;
  /// The fleet without unit `index` (leave-one-unit-out training set).
  [[nodiscard]] Fleet without_unit(std::size_t index) const;
};

/// Columns of `available` in the order of `wanted`. @throws phm::invalid_argument naming
/// `where`, the first feature of `wanted` missing from `available`, and the available names.
[[nodiscard]] std::vector<Index> match_features(const std::vector<std::string>& wanted,
                                                const std::vector<std::string>& available, const char* where);

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_FLEET_HPP
