// Fleet scoring (include/phm/sweep/fleet.hpp).
#include <phm/io.hpp>
#include <phm/sweep/fleet.hpp>

#include <algorithm>
#include <chrono>
#include <set>

namespace phm::sweep {

using nlohmann::json;

FleetScoring fleet_scoring(const json& model_document, std::vector<std::filesystem::path> units,
                           std::optional<double> hi_h, std::optional<double> hi_f) {
  FleetScoring f;
  f.model_document = model_document;
  f.model = health::indicator_from_json(model_document);
  PHM_CHECK(model_document.contains("columns") && model_document["columns"].is_array(), "model.columns",
            "the indicator file names no feature columns (write it with phm reproduce or phm gmm fit)");
  f.columns = model_document["columns"].get<std::vector<std::string>>();
  PHM_CHECK(static_cast<Index>(f.columns.size()) == f.model->n_features(), "model.columns", "names ", f.columns.size(),
            " columns for an indicator of ", f.model->n_features(), " features");
  PHM_CHECK(!units.empty(), "units", "no unit files given");
  std::set<std::string> seen;
  for (const auto& u : units) PHM_CHECK(seen.insert(u.string()).second, "units", u.string(), " is given twice");
  f.units = std::move(units);
  PHM_CHECK(hi_h.has_value() == hi_f.has_value(), "reference", "give both HI_H and HI_F, or neither");
  if (hi_h) {
    PHM_CHECK(*hi_f > *hi_h, "reference", "HI_F (", *hi_f, ") must exceed HI_H (", *hi_h, ")");
    health::HealthReference r;
    r.hi_h = *hi_h;
    r.hi_f = *hi_f;
    f.reference = r;
  }
  return f;
}

std::vector<std::string> fleet_columns(const FleetScoring& f) {
  std::vector<std::string> c{"windows", "hi_median", "hi_mean", "hi_max", "hi_last"};
  if (f.reference) {
    c.emplace_back("rul_median");
    c.emplace_back("fraction_failed");
  }
  return c;
}

PointRecord score_unit(const FleetScoring& f, std::size_t index) {
  PointRecord record;
  record.index = index;
  const auto start = std::chrono::steady_clock::now();
  try {
    PHM_CHECK(index < f.units.size(), "phm::sweep::score_unit", "unit ", index, " of ", f.units.size());
    const auto& path = f.units[index];
    const io::Table table = io::read_table(path);
    PHM_CHECK(table.rows() > 0, path.string(), "holds no rows");
    const Vector hi = f.model->evaluate(table.matrix(f.columns));
    const auto fmt = [](double v) { return io::format_number(v); };
    record.cells = {std::to_string(hi.size()), fmt(health::median(hi)), fmt(hi.mean()), fmt(hi.maxCoeff()),
                    fmt(hi[hi.size() - 1])};
    if (f.reference) {
      record.cells.push_back(fmt(f.reference->normalized_rul(health::median(hi))));
      record.cells.push_back(fmt(static_cast<double>((hi.array() > f.reference->hi_f).count()) / static_cast<double>(hi.size())));
    }
    record.ok = true;
  } catch (const std::exception& e) {
    record.error = e.what();
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

json fleet_to_json(const FleetScoring& f) {
  json units = json::array();
  for (const auto& u : f.units) units.push_back(u.string());
  json doc = {{"format", "phm.fleet_scoring"}, {"version", 1}, {"model", f.model_document}, {"units", units}};
  if (f.reference) doc["reference"] = {{"hi_h", f.reference->hi_h}, {"hi_f", f.reference->hi_f}};
  return doc;
}

}  // namespace phm::sweep
