// What a sweep costs beside its points: the hand-out of the thread executor (a no-op point), a
// checkpoint write (one atomic file per finished point), results.csv of 1,024 rows, and one
// pipeline point of the 64-point benchmark design (bench/sweep_ranks.sh) for scale.
//
//   build/dev/bench/bench_sweep
//
// The ranks benchmark (1 vs 2 MPI ranks, 64 points) is bench/sweep_ranks.sh; docs/sweep.md
// ("Performance") has the figures and the weak-scaling estimate built from these numbers.
#include <phm/io.hpp>
#include <phm/sweep.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

fs::path scratch(const char* name) {
  const fs::path dir = fs::temp_directory_path() / ("phm_bench_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "points");
  return dir;
}

phm::sweep::PointRecord fake_record(std::size_t i) {
  phm::sweep::PointRecord r;
  r.index = i;
  r.ok = true;
  r.cells.assign(phm::sweep::result_columns().size(), "0.123456789012345");
  return r;
}

/// Per point: the shared counter, the worker's queue and the sink call, with nothing to compute.
void BM_thread_handout(benchmark::State& state) {
  std::vector<std::size_t> todo(1024);
  for (std::size_t i = 0; i < todo.size(); ++i) todo[i] = i;
  phm::sweep::ThreadExecutor pool(2);
  for (auto _ : state) {
    std::size_t n = 0;
    pool.run(todo, fake_record, [&](phm::sweep::PointRecord&&) { ++n; });
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(todo.size()));
}
BENCHMARK(BM_thread_handout)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// One checkpoint: JSON of a full record to a temporary file, renamed into place.
void BM_checkpoint_write(benchmark::State& state) {
  const fs::path dir = scratch("checkpoint");
  std::size_t i = 0;
  for (auto _ : state) phm::sweep::detail::save_checkpoint(dir, fake_record(i++ % 1024));
  state.SetItemsProcessed(state.iterations());
  fs::remove_all(dir);
}
BENCHMARK(BM_checkpoint_write)->Unit(benchmark::kMicrosecond);

/// results.csv + times.csv of 1,024 points.
void BM_results_tables(benchmark::State& state) {
  const fs::path dir = scratch("tables");
  const auto design = phm::sweep::design_from_json(
      {{"format", "phm.sweep"}, {"latin_hypercube", {{"count", 1024}, {"ranges", {{"scenario.alpha_noise", {1.0, 8.0}}}}}}});
  const auto layout = phm::sweep::detail::pipeline_layout(design);
  for (auto _ : state) {
    std::vector<phm::sweep::PointRecord> records;
    for (std::size_t i = 0; i < 1024; ++i) records.push_back(fake_record(i));
    phm::sweep::detail::write_tables(dir, layout, records);
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_results_tables)->Unit(benchmark::kMillisecond);

/// One point of the ranks benchmark's design (6 s modes, no LSTM), single-threaded.
void BM_pipeline_point(benchmark::State& state) {
  const auto design = phm::sweep::design_from_json(nlohmann::json::parse(R"({"format": "phm.sweep",
      "base": {"scenario": {"duration": 6}, "lstm": {"enabled": false}},
      "grid": {"scenario.alpha_noise": [2.0]}})"));
  for (auto _ : state) {
    const auto record = phm::sweep::evaluate_point(design, 0);
    if (!record.ok) state.SkipWithError(record.error.c_str());
  }
}
BENCHMARK(BM_pipeline_point)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
