// phm::fleet long tables: group rows by unit, check the time order, select feature columns.
#include <phm/fleet/table.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace phm::fleet {

namespace {

constexpr const char* where = "phm::fleet::split_units";

std::vector<std::string> feature_columns(const io::Table& table, const TableOptions& options,
                                         std::string_view source) {
  std::vector<std::string> names = options.columns;
  if (names.empty()) names = table.numeric_names({options.unit_column, options.time_column});
  PHM_CHECK(!names.empty(), where, source, ": no numeric feature column besides '", options.unit_column, "' and '",
            options.time_column, "'");
  for (const auto& n : names) {
    PHM_CHECK(n != options.unit_column && n != options.time_column, where, source, ": '", n,
              "' is the unit or time column, not a feature");
    PHM_CHECK(table.has(n), where, source, ": no column named '", n, "'");
    PHM_CHECK(table.is_numeric(table.index(n)), where, source, ": column '", n, "' is not numeric");
  }
  return names;
}

}  // namespace

prognostics::Fleet split_units(const io::Table& table, const TableOptions& options, std::string_view source) {
  PHM_CHECK(table.has(options.unit_column), where, source, ": no unit column '", options.unit_column, "'");
  PHM_CHECK(table.has(options.time_column), where, source, ": no time column '", options.time_column, "'");
  PHM_CHECK(table.is_numeric(table.index(options.time_column)), where, source, ": time column '",
            options.time_column, "' is not numeric");
  PHM_CHECK(table.rows() > 0, where, source, ": no data row");
  prognostics::Fleet fleet;
  fleet.feature_names = feature_columns(table, options, source);
  const std::vector<std::string> ids = table.text(options.unit_column);
  const Vector time = table.column(options.time_column);
  const Matrix x = table.matrix(fleet.feature_names);

  std::unordered_map<std::string, std::size_t> position;
  std::vector<std::vector<Index>> rows;
  for (std::size_t r = 0; r < ids.size(); ++r) {
    const auto [it, fresh] = position.try_emplace(ids[r], rows.size());
    if (fresh) rows.emplace_back();
    rows[it->second].push_back(static_cast<Index>(r));
  }
  fleet.units.resize(rows.size());
  for (const auto& [id, u] : position) fleet.units[u].name = id;
  for (std::size_t u = 0; u < rows.size(); ++u) {
    auto& unit = fleet.units[u];
    const auto& idx = rows[u];
    PHM_CHECK(idx.size() >= 2, where, source, " line ", idx.front() + 2, ": unit '", unit.name,
              "' has a single row; a history needs at least two");
    unit.time.resize(static_cast<Index>(idx.size()));
    unit.features.resize(static_cast<Index>(idx.size()), x.cols());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const Index r = idx[k];
      const double t = time(r);
      PHM_CHECK(std::isfinite(t), where, source, " line ", r + 2, ": unit '", unit.name, "': time '",
                options.time_column, "' is not finite (", t, ")");
      PHM_CHECK(k == 0 || t > unit.time(static_cast<Index>(k) - 1), where, source, " line ", r + 2, ": unit '",
                unit.name, "': time ", t, " does not increase (previous row of the unit has ",
                unit.time(static_cast<Index>(k) - 1), ")");
      for (Index c = 0; c < x.cols(); ++c)
        PHM_CHECK(std::isfinite(x(r, c)), where, source, " line ", r + 2, ": unit '", unit.name, "': column '",
                  fleet.feature_names[static_cast<std::size_t>(c)], "' is not finite (", x(r, c), ")");
      unit.time(static_cast<Index>(k)) = t;
      unit.features.row(static_cast<Index>(k)) = x.row(r);
    }
  }
  return fleet;
}

prognostics::Fleet read_unit_table(const std::filesystem::path& path, const TableOptions& options) {
  return split_units(io::read_csv(path), options, path.string());
}

io::Table to_table(const prognostics::Fleet& fleet, std::string_view unit_column, std::string_view time_column) {
  std::vector<std::string> ids;
  Index n = 0;
  for (const auto& u : fleet.units) n += u.time.size();
  Vector time(n);
  Matrix values(n, static_cast<Index>(fleet.feature_names.size()));
  Index r = 0;
  for (const auto& u : fleet.units) {
    ids.insert(ids.end(), static_cast<std::size_t>(u.time.size()), u.name);
    time.segment(r, u.time.size()) = u.time;
    values.middleRows(r, u.time.size()) = u.features;
    r += u.time.size();
  }
  io::Table table;
  table.add_column(std::string(unit_column), std::move(ids));
  table.add_column(std::string(time_column), time);
  table.add_columns(fleet.feature_names, values);
  return table;
}

}  // namespace phm::fleet
