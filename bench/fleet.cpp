// The FEMTO / PRONOSTIA fleet of the IEEE PHM 2012 challenge end to end: all 17 bearings
// (Learning_set + Test_set, 24,000+ snapshots × 2 channels × 2,560 samples) read and featurised
// (phm::fleet::read_snapshot_folders, std::thread over files), then a RUL estimator fitted on the 6
// learning bearings and used at the end of the 11 test bearings.
//
//   PHM_FEMTO=/path/to/femto build/dev/bench/bench_fleet [--benchmark_repetitions=3]
//
// bench/peers/femto_peer.py does the read + features with NumPy on the same files.
#include <phm/fleet.hpp>
#include <phm/prognostics.hpp>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

namespace {

namespace fs = std::filesystem;

fs::path femto_root() {
  const char* env = std::getenv("PHM_FEMTO");
  return env ? fs::path(env) : fs::path("/work/data/femto");
}

std::vector<fs::path> folders(const char* set) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(femto_root() / set))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

phm::fleet::SnapshotOptions femto_options(unsigned threads) {
  return {.pattern = "acc_*.csv", .columns = {"5", "6"}, .sampling_rate = 25600.0, .interval = 10.0,
          .threads = threads, .progress = {}};
}

void BM_femto_read_featurise(benchmark::State& state) {
  auto all = folders("Learning_set");
  const auto test = folders("Test_set");
  all.insert(all.end(), test.begin(), test.end());
  std::size_t snapshots = 0;
  for (auto _ : state) {
    const auto fleet = phm::fleet::read_snapshot_folders(all, femto_options(static_cast<unsigned>(state.range(0))));
    snapshots = 0;
    for (const auto& u : fleet.units) snapshots += static_cast<std::size_t>(u.rows());
    benchmark::DoNotOptimize(fleet.units.data());
  }
  state.counters["snapshots"] = static_cast<double>(snapshots);
  state.counters["units"] = static_cast<double>(all.size());
}
BENCHMARK(BM_femto_read_featurise)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_femto_read_fit_predict(benchmark::State& state) {
  const auto learning = folders("Learning_set");
  const auto test = folders("Test_set");
  for (auto _ : state) {
    const auto train = phm::fleet::read_snapshot_folders(learning, femto_options(0));
    const auto cut = phm::fleet::read_snapshot_folders(test, femto_options(0));
    const auto estimator = phm::prognostics::RulEstimator::fit(train, {});
    for (const auto& unit : cut.units) benchmark::DoNotOptimize(estimator.predict(unit, 0.9).rul);
  }
}
BENCHMARK(BM_femto_read_fit_predict)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
