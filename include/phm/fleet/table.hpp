// phm::fleet — long tables: one row per unit and time (a unit column, a time column, feature
// columns), e.g. machines logging condition indicators once per cycle. See docs/fleet.md.
#ifndef PHM_FLEET_TABLE_HPP
#define PHM_FLEET_TABLE_HPP

#include <phm/core.hpp>
#include <phm/prognostics/fleet.hpp>
#include <phm/io.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace phm::fleet {

struct TableOptions {
  std::string unit_column = "unit";  ///< text or numeric unit id
  std::string time_column = "time";  ///< numeric, strictly increasing within each unit
  /// Feature columns; empty = every numeric column other than the unit and time columns.
  std::vector<std::string> columns{};
};

/**
 * @brief Split a long table into units (in order of first appearance); rows of different units may
 * interleave, rows of one unit must come in strictly increasing time.
 *
 * `source` names the input in messages; rows are numbered as lines of the file (header = line 1).
 * @throws phm::invalid_argument on a missing column, a non-numeric feature or time column, a
 *         non-finite value (row and column named), non-increasing times within a unit (row and unit
 *         named), a unit with a single row, or no feature column.
 */
[[nodiscard]] prognostics::Fleet split_units(const io::Table& table, const TableOptions& options = {},
                                       std::string_view source = "<table>");

/// io::read_csv(path) then split_units().
[[nodiscard]] prognostics::Fleet read_unit_table(const std::filesystem::path& path, const TableOptions& options = {});

/// The long-table form of a fleet: unit, time and one column per feature (the inverse of split_units).
[[nodiscard]] io::Table to_table(const prognostics::Fleet& fleet, std::string_view unit_column = "unit",
                                 std::string_view time_column = "time");

}  // namespace phm::fleet

#endif  // PHM_FLEET_TABLE_HPP
