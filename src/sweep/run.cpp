// Points through the pipeline, the thread executor and the sweep folder
// (include/phm/sweep/run.hpp, docs/sweep.md).
#include <phm/io.hpp>
#include <phm/sweep/detail/local_pool.hpp>
#include <phm/sweep/run.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

namespace phm::sweep {

using nlohmann::json;
namespace fs = std::filesystem;

void ThreadExecutor::run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const auto threads = static_cast<unsigned>(std::min<std::size_t>(threads_ == 0 ? hw : threads_, todo.size()));
  std::size_t next = 0;
  detail::LocalPool pool(threads, [&]() -> std::optional<std::size_t> {
    if (next == todo.size()) return std::nullopt;
    return todo[next++];
  }, task);
  // A sink that throws (a full disk) stops the hand-out; the pool joins its threads on the way out.
  while (!pool.finished())
    if (auto record = pool.pop(std::chrono::milliseconds(200))) sink(std::move(*record));
}

namespace {

std::string num(double v) { return io::format_number(v); }
std::string flag(bool b) { return b ? "1" : "0"; }

/// Claim 1's numbers: Spearman of the GMM-NLL mode medians with the mode order, and how many
/// degraded modes lie above every healthy one (as pipeline::check_claims measures them).
std::pair<double, int> trend_numbers(const pipeline::Results& r) {
  const auto gmm = r.indicator_index("gmm");
  Vector medians(static_cast<Index>(r.modes.size()));
  double healthy_max = -INFINITY;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    medians[static_cast<Index>(k)] = r.modes[k].indicators[gmm].median_hi;
    if (r.modes[k].healthy) healthy_max = std::max(healthy_max, medians[static_cast<Index>(k)]);
  }
  int above = 0;
  for (std::size_t k = 0; k < r.modes.size(); ++k)
    above += !r.modes[k].healthy && medians[static_cast<Index>(k)] > healthy_max ? 1 : 0;
  return {medians.size() >= 2 ? spearman_with_order(medians) : 0.0, above};
}

std::vector<std::string> result_cells(const pipeline::Results& r, const pipeline::ClaimThresholds& thresholds) {
  const auto claims = pipeline::check_claims(r, thresholds);
  const auto [rho, above] = trend_numbers(r);
  const auto& gmm = r.indicator("gmm").quality;
  const auto& maha = r.indicator("mahalanobis").quality;
  const auto& severe = r.modes.back();
  const double target = severe.sequence_target.size() ? health::median(severe.sequence_target) : std::nan("");
  const double nan = std::nan("");
  const bool lstm = r.lstm_trained;
  return {flag(claims[0].reproduced),
          num(rho),
          std::to_string(above),
          flag(claims[1].reproduced),
          std::to_string(r.selection.candidates[r.selection.best].n_components),
          num(r.mahalanobis_false_alarm),
          num(gmm.min_auc),
          num(maha.min_auc),
          num(gmm.median_monotonicity),
          num(maha.median_monotonicity),
          lstm ? flag(claims[2].reproduced) : "nan",
          severe.name,
          num(severe.indicators[r.indicator_index("gmm")].mode_rul),
          num(target),
          num(lstm ? severe.median_prediction : nan),
          num(lstm ? severe.median_test_prediction : nan),
          num(lstm ? r.test_rmse : nan),
          flag(claims[0].reproduced && claims[1].reproduced && lstm && claims[2].reproduced)};
}

fs::path checkpoint_path(const fs::path& dir, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.json", index);
  return dir / "points" / name;
}

/// Written at once (not with the command's outputs): a checkpoint must survive a killed run.
void write_now(const fs::path& path, std::string_view content) {
  io::OutputSet set;
  set.add(path, content);
  set.commit();
}

/// Index of a checkpoint file name "<digits>.json", or nothing for any other file.
std::optional<std::size_t> checkpoint_index(const std::string& name) {
  if (name.size() <= 5 || name.substr(name.size() - 5) != ".json") return std::nullopt;
  std::size_t index = 0;
  const char* end = name.data() + name.size() - 5;
  const auto r = std::from_chars(name.data(), end, index);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return index;
}

}  // namespace

std::vector<std::string> result_columns() {
  return {"claim1",          "claim1_spearman",    "claim1_modes_above",  "claim2",
          "gmm_components",  "mahalanobis_false_alarm", "gmm_min_auc",   "mahalanobis_min_auc",
          "gmm_median_monotonicity", "mahalanobis_median_monotonicity", "claim3", "severe_mode",
          "severe_rul_s5",   "severe_target",      "severe_rul_s6",       "severe_rul_s6_test",
          "test_rmse",       "all_claims"};
}

PointRecord evaluate_point(const Design& design, std::size_t index) {
  PointRecord record;
  record.index = index;
  const auto start = std::chrono::steady_clock::now();
  try {
    const auto results = pipeline::run(point_config(design, index));
    record.cells = result_cells(results, design.claims);
    record.ok = true;
  } catch (const std::exception& e) {
    record.error = e.what();
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

namespace detail {

ResultsLayout pipeline_layout(const Design& design) {
  ResultsLayout layout;
  layout.parameters = design.parameters;
  layout.columns = result_columns();
  for (const auto& p : design.points) {
    std::vector<std::string> cells;
    for (const auto& v : p) cells.push_back(format_value(v));
    layout.values.push_back(std::move(cells));
  }
  return layout;
}

std::vector<std::size_t> prepare_folder(const fs::path& dir, const json& echo, std::vector<PointRecord>& finished,
                                        std::size_t total) {
  const std::string design_text = echo.dump(2) + "\n";
  const fs::path design_file = dir / "design.json";
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    PHM_CHECK(fs::is_directory(dir), dir.string(), "exists and is not a folder");
    if (fs::exists(design_file)) {
      PHM_CHECK(io::read_file(design_file) == design_text, design_file.string(),
                "holds another sweep's design; use another output folder to run this one, or the same design to resume");
    } else {
      PHM_CHECK(fs::is_empty(dir), dir.string(), "is not empty and holds no design.json (not a sweep folder); refusing to write into it");
    }
  }
  fs::create_directories(dir / "points");
  if (!fs::exists(design_file)) write_now(design_file, design_text);
  std::vector<bool> done(total, false);
  for (const auto& entry : fs::directory_iterator(dir / "points")) {
    const auto index = checkpoint_index(entry.path().filename().string());
    if (!index || !entry.is_regular_file()) continue;
    const std::string where = entry.path().string();
    PHM_CHECK(*index < total, where, "point ", *index, " is beyond the design's ", total, " points");
    auto record = record_from_json(io::parse_json(io::read_file(entry.path()), where), where);
    PHM_CHECK(record.index == *index, where, "holds point ", record.index);
    if (!record.ok) continue;  // failed points run again: the failure may have been the machine's
    done[*index] = true;
    finished.push_back(std::move(record));
  }
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < total; ++i)
    if (!done[i]) todo.push_back(i);
  return todo;
}

void save_checkpoint(const fs::path& dir, const PointRecord& record) {
  write_now(checkpoint_path(dir, record.index), record_to_json(record).dump() + "\n");
}

void write_tables(const fs::path& dir, const ResultsLayout& layout, std::vector<PointRecord>& records) {
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  const std::size_t n = records.size();
  std::vector<std::vector<std::string>> cols(1 + layout.parameters.size() + layout.columns.size() + 2,
                                             std::vector<std::string>(n));
  std::vector<std::string> index(n), rank(n), seconds(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& r = records[i];
    std::size_t c = 0;
    cols[c++][i] = std::to_string(r.index);
    for (const auto& v : layout.values.at(r.index)) cols[c++][i] = v;
    PHM_CHECK(!r.ok || r.cells.size() == layout.columns.size(), "phm::sweep", "point ", r.index, " has ",
              r.cells.size(), " result cells, expected ", layout.columns.size());
    for (std::size_t k = 0; k < layout.columns.size(); ++k) cols[c++][i] = r.ok ? r.cells[k] : "";
    cols[c++][i] = r.ok ? "ok" : "failed";
    cols[c++][i] = r.error;
    index[i] = std::to_string(r.index);
    rank[i] = std::to_string(r.rank);
    seconds[i] = io::format_number(r.seconds);
  }
  std::vector<std::string> names{"index"};
  names.insert(names.end(), layout.parameters.begin(), layout.parameters.end());
  names.insert(names.end(), layout.columns.begin(), layout.columns.end());
  names.emplace_back("status");
  names.emplace_back("error");
  io::Table results, times;
  for (std::size_t c = 0; c < names.size(); ++c) results.add_column(names[c], std::move(cols[c]));
  times.add_column("index", std::move(index));
  times.add_column("rank", std::move(rank));
  times.add_column("seconds", std::move(seconds));
  io::OutputSet set;
  set.add(dir / "results.csv", io::format_csv(results));
  set.add(dir / "times.csv", io::format_csv(times));
  set.commit();
}

}  // namespace detail

}  // namespace phm::sweep
