// phm::prognostics::Fleet: validation and selection of run-to-failure data.
#include <phm/prognostics/fleet.hpp>

#include <cmath>
#include <set>

namespace phm::prognostics {

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

double UnitHistory::last_time() const {
  PHM_CHECK(time.size() > 0, "phm::prognostics::UnitHistory::last_time", "unit '", name, "' has no rows");
  return time[time.size() - 1];
}

UnitHistory UnitHistory::prefix(Index n) const {
  PHM_CHECK(n > 0 && n <= rows(), "phm::prognostics::UnitHistory::prefix", "unit '", name, "': rows must be in [1, ",
            rows(), "], got ", n);
  UnitHistory out{name, time.head(n), features.topRows(n), n == rows() && complete};
  return out;
}

void UnitHistory::validate(Index n_features, const char* where) const {
  PHM_CHECK(!name.empty(), where, "a unit has an empty name");
  PHM_CHECK(time.size() >= 2, where, "unit '", name, "' has ", time.size(), " row(s); at least 2 are needed");
  PHM_CHECK(features.rows() == time.size(), where, "unit '", name, "' has ", time.size(), " times but ",
            features.rows(), " feature rows");
  PHM_CHECK(features.cols() == n_features, where, "unit '", name, "' has ", features.cols(), " feature columns but ",
            n_features, " feature names");
  for (Index i = 0; i < time.size(); ++i) {
    PHM_CHECK(std::isfinite(time[i]) && time[i] >= 0.0, where, "unit '", name, "' row ", i,
              ": time must be finite and >= 0, got ", time[i]);
    PHM_CHECK(i == 0 || time[i] > time[i - 1], where, "unit '", name, "' row ", i, ": time ", time[i],
              " is not after the previous time ", i > 0 ? time[i - 1] : 0.0, " (times must be strictly increasing)");
    for (Index j = 0; j < features.cols(); ++j)
      PHM_CHECK(std::isfinite(features(i, j)), where, "unit '", name, "' row ", i, " feature column ", j,
                ": non-finite value ", features(i, j));
  }
}

void Fleet::validate() const {
  constexpr const char* where = "phm::prognostics::Fleet::validate";
  PHM_CHECK(!feature_names.empty(), where, "the fleet has no features");
  PHM_CHECK(!units.empty(), where, "the fleet has no units");
  std::set<std::string> seen_features;
  for (const auto& f : feature_names) {
    PHM_CHECK(!f.empty(), where, "a feature name is empty");
    PHM_CHECK(seen_features.insert(f).second, where, "feature '", f, "' appears twice");
  }
  std::set<std::string> seen_units;
  for (const auto& unit : units) {
    unit.validate(static_cast<Index>(feature_names.size()), where);
    PHM_CHECK(seen_units.insert(unit.name).second, where, "unit '", unit.name, "' appears twice");
  }
}

std::vector<Index> match_features(const std::vector<std::string>& wanted, const std::vector<std::string>& available,
                                  const char* where) {
  std::vector<Index> columns;
  columns.reserve(wanted.size());
  for (const auto& name : wanted) {
    Index found = -1;
    for (std::size_t j = 0; j < available.size(); ++j)
      if (available[j] == name) found = static_cast<Index>(j);
    PHM_CHECK(found >= 0, where, "feature '", name, "' is missing (available: ", join(available), ")");
    columns.push_back(found);
  }
  return columns;
}

Index Fleet::feature_index(const std::string& name) const {
  return match_features({name}, feature_names, "phm::prognostics::Fleet::feature_index").front();
}

Fleet Fleet::select_features(const std::vector<std::string>& names) const {
  const auto columns = match_features(names, feature_names, "phm::prognostics::Fleet::select_features");
  Fleet out{names, {}};
  out.units.reserve(units.size());
  for (const auto& unit : units) {
    UnitHistory u{unit.name, unit.time, Matrix(unit.features.rows(), static_cast<Index>(columns.size())),
                  unit.complete};
    for (std::size_t j = 0; j < columns.size(); ++j) u.features.col(static_cast<Index>(j)) = unit.features.col(columns[j]);
    out.units.push_back(std::move(u));
  }
  return out;
}

Fleet Fleet::without_unit(std::size_t index) const {
  PHM_CHECK(index < units.size(), "phm::prognostics::Fleet::without_unit", "index ", index, " out of range (", units.size(),
            " units)");
  Fleet out{feature_names, {}};
  for (std::size_t i = 0; i < units.size(); ++i)
    if (i != index) out.units.push_back(units[i]);
  return out;
}

}  // namespace phm::prognostics
