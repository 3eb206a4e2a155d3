// The sweep folder: checkpoints, resume after a killed run, failed points reported and retried,
// another design refused; and one real pipeline point (tiny) with its result cells.
#include <phm/io.hpp>
#include <phm/sweep.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <unistd.h>
#include <sstream>
#include <stdexcept>

using nlohmann::json;
namespace fs = std::filesystem;
using phm::sweep::PointRecord;

namespace {

/// Removes the test folders when the test process ends.
struct Cleanup {
  std::vector<fs::path> dirs;
  ~Cleanup() {
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
} cleanup;

fs::path fresh_dir(const std::string& name) {
  // the process id keeps concurrent builds (dev, asan) apart
  const fs::path dir = fs::temp_directory_path() / ("phm_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  cleanup.dirs.push_back(dir);
  return dir;
}

phm::sweep::Design noise_grid(int n) {
  json values = json::array();
  for (int i = 0; i < n; ++i) values.push_back(0.5 + i);
  return phm::sweep::design_from_json({{"format", "phm.sweep"}, {"grid", {{"scenario.alpha_noise", values}}}});
}

/// A cheap stand-in for a pipeline point: cells derived from the index; `fail` indices fail.
struct FakeTask {
  std::atomic<int>* calls;
  std::set<std::size_t> fail;
  PointRecord operator()(std::size_t i) const {
    ++*calls;
    PointRecord r;
    r.index = i;
    r.ok = !fail.count(i);
    // (std::ostringstream: GCC 12 -O3 gives a false -Wrestrict on string concatenation here)
    std::ostringstream label, error;
    label << 'x' << i;
    error << "point " << i << " exploded";
    if (r.ok) r.cells = {std::to_string(i * i), label.str()};
    else r.error = error.str();
    r.seconds = 0.001 * static_cast<double>(i);
    return r;
  }
};

phm::sweep::ResultsLayout fake_layout(const phm::sweep::Design& d) {
  auto layout = phm::sweep::detail::pipeline_layout(d);
  layout.columns = {"square", "label"};
  return layout;
}

/// An executor that computes the first `limit` points and then dies (as a killed run would).
struct DyingExecutor {
  std::size_t limit;
  void run(const std::vector<std::size_t>& todo, const phm::sweep::PointTask& task, const phm::sweep::PointSink& sink) {
    for (std::size_t k = 0; k < todo.size(); ++k) {
      if (k == limit) throw std::runtime_error("killed");
      sink(task(todo[k]));
    }
  }
  static bool writes() { return true; }
};
static_assert(phm::sweep::Executor<DyingExecutor>);
static_assert(phm::sweep::Executor<phm::sweep::ThreadExecutor>);

std::string run_fake(const fs::path& dir, const phm::sweep::Design& d, FakeTask task, unsigned threads,
                     phm::sweep::SweepSummary* summary = nullptr) {
  phm::sweep::ThreadExecutor pool(threads);
  auto s = phm::sweep::run_records(dir, phm::sweep::design_to_json(d), fake_layout(d), task, pool, {});
  if (summary) *summary = s;
  return phm::io::read_file(dir / "results.csv");
}

}  // namespace

TEST_CASE("folder: results do not depend on the thread count", "[sweep]") {
  const auto d = noise_grid(9);
  std::atomic<int> calls{0};
  const std::string one = run_fake(fresh_dir("t1"), d, {&calls, {}}, 1);
  const fs::path dir3 = fresh_dir("t3");
  const std::string three = run_fake(dir3, d, {&calls, {}}, 3);
  CHECK(calls == 18);
  CHECK(one == three);
  CHECK(one.substr(0, one.find('\n')) == "index,scenario.alpha_noise,square,label,status,error");
  CHECK(one.find("\n8,8.5,64,x8,ok,\n") != std::string::npos);
  // wall times live in times.csv, never in results.csv
  CHECK(phm::io::read_file(dir3 / "times.csv").find("index,rank,seconds") == 0);
}

TEST_CASE("folder: a killed sweep resumes without redoing finished points", "[sweep]") {
  const auto d = noise_grid(10);
  const fs::path dir = fresh_dir("resume");
  std::atomic<int> calls{0};
  DyingExecutor dying{4};
  const FakeTask task{&calls, {}};
  CHECK_THROWS_WITH(phm::sweep::run_records(dir, phm::sweep::design_to_json(d), fake_layout(d), task, dying, {}), "killed");
  CHECK(calls == 4);
  CHECK_FALSE(fs::exists(dir / "results.csv"));
  CHECK(fs::exists(dir / "points" / "000003.json"));
  std::size_t progress_first = 0;
  phm::sweep::SweepOptions options;
  options.progress = [&](std::string_view stage, std::size_t done, std::size_t total) {
    CHECK(stage == "sweep");
    CHECK(total == 10);
    if (progress_first == 0) progress_first = done + 1;
  };
  phm::sweep::ThreadExecutor pool(2);
  const auto summary = phm::sweep::run_records(dir, phm::sweep::design_to_json(d), fake_layout(d), task, pool, options);
  CHECK(calls == 10);  // 4 before the kill, 6 after
  CHECK(summary.resumed == 4);
  CHECK(summary.computed == 6);
  CHECK(progress_first == 5);  // the first report already counts the 4 resumed points
  std::atomic<int> fresh_calls{0};
  CHECK(phm::io::read_file(dir / "results.csv") == run_fake(fresh_dir("resume_ref"), d, {&fresh_calls, {}}, 1));
}

TEST_CASE("folder: a failed point is reported with its reason, the others are kept", "[sweep]") {
  const auto d = noise_grid(6);
  const fs::path dir = fresh_dir("failure");
  std::atomic<int> calls{0};
  phm::sweep::SweepSummary summary;
  const std::string csv = run_fake(dir, d, {&calls, {2, 4}}, 2, &summary);
  REQUIRE(summary.failed.size() == 2);
  CHECK(summary.failed[0].index == 2);
  CHECK(summary.failed[0].error == "point 2 exploded");
  CHECK(summary.failed[1].index == 4);
  CHECK(csv.find("\n2,2.5,,,failed,point 2 exploded\n") != std::string::npos);
  CHECK(csv.find("\n3,3.5,9,x3,ok,\n") != std::string::npos);
  // rerun: only the failed points run again
  calls = 0;
  const std::string fixed = run_fake(dir, d, {&calls, {}}, 2, &summary);
  CHECK(calls == 2);
  CHECK(summary.failed.empty());
  CHECK(fixed.find("\n2,2.5,4,x2,ok,\n") != std::string::npos);
}

TEST_CASE("folder: another design or a user's folder is refused", "[sweep]") {
  const fs::path dir = fresh_dir("other");
  std::atomic<int> calls{0};
  (void)run_fake(dir, noise_grid(2), {&calls, {}}, 1);
  CHECK_THROWS_WITH(run_fake(dir, noise_grid(3), {&calls, {}}, 1), Catch::Contains("holds another sweep's design"));
  const fs::path user = fresh_dir("user");
  fs::create_directories(user);
  phm::io::write_file_atomic(user / "notes.txt", "mine");
  CHECK_THROWS_WITH(run_fake(user, noise_grid(2), {&calls, {}}, 1), Catch::Contains("holds no design.json"));
  CHECK(phm::io::read_file(user / "notes.txt") == "mine");
  // a corrupt checkpoint names its file
  phm::io::write_file_atomic(dir / "points" / "000001.json", "{\"index\": 1}");
  CHECK_THROWS_WITH(run_fake(dir, noise_grid(2), {&calls, {}}, 1), Catch::Contains("000001.json: not a point record"));
}

TEST_CASE("one tiny pipeline point gives every result cell, a refused value fails the point only", "[sweep]") {
  const auto d = phm::sweep::design_from_json(json::parse(R"({"format": "phm.sweep",
      "base": {"scenario": {"duration": 2, "transient": 0.5}, "lstm": {"enabled": false}, "gmm": {"k_max": 2, "restarts": 1}},
      "grid": {"drivetrain.stiffness": [50, -1]}})"));
  const auto ok = phm::sweep::evaluate_point(d, 0);
  INFO(ok.error);
  REQUIRE(ok.ok);
  const auto columns = phm::sweep::result_columns();
  REQUIRE(ok.cells.size() == columns.size());
  const auto cell = [&](const std::string& name) {
    return ok.cells[static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin())];
  };
  CHECK(cell("severe_mode") == "M9");
  CHECK(cell("claim3") == "nan");  // the LSTM was not asked for
  CHECK(cell("all_claims") == "0");
  CHECK((cell("claim1") == "0" || cell("claim1") == "1"));
  const double auc = std::stod(cell("gmm_min_auc"));
  CHECK(auc >= 0.0);
  CHECK(auc <= 1.0);
  // the same point twice: the same cells (seeded end to end)
  CHECK(phm::sweep::evaluate_point(d, 0).cells == ok.cells);
  const auto bad = phm::sweep::evaluate_point(d, 1);
  CHECK_FALSE(bad.ok);
  CHECK_THAT(bad.error, Catch::Contains("drivetrain.stiffness"));
}
