// phm::io readers: numeric CSV parse speed (bytes/s), .npy parse, and the FEMTO snapshot
// folder read. The inputs come from bench/peers/io_peer.py (the same files its NumPy peer
// reads) through environment variables, so both sides parse identical bytes:
//   PHM_BENCH_CSV   numeric CSV with a header row      PHM_BENCH_NPY  the same table as .npy
//   PHM_FEMTO_DIR   e.g. /work/data/femto/Learning_set/Bearing1_1 (acc_*.csv, headerless)
#include <phm/io.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

std::string env_file(const char* name, benchmark::State& state) {
  const char* p = std::getenv(name);
  if (p == nullptr) state.SkipWithError((std::string(name) + " is not set (run bench/peers/io_peer.py)").c_str());
  return p ? p : "";
}

void BM_parse_csv_table(benchmark::State& state) {
  const std::string path = env_file("PHM_BENCH_CSV", state);
  if (path.empty()) return;
  const std::string text = phm::io::read_file(path);
  for (auto _ : state) benchmark::DoNotOptimize(phm::io::parse_csv(text, path));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}

void BM_parse_delimited(benchmark::State& state) {
  const std::string path = env_file("PHM_BENCH_CSV", state);
  if (path.empty()) return;
  const std::string text = phm::io::read_file(path);
  for (auto _ : state) benchmark::DoNotOptimize(phm::io::parse_delimited(text, {}, path));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}

void BM_read_npy(benchmark::State& state) {
  const std::string path = env_file("PHM_BENCH_NPY", state);
  if (path.empty()) return;
  for (auto _ : state) benchmark::DoNotOptimize(phm::io::read_table(path));
}

void BM_read_femto_folder(benchmark::State& state) {
  const std::string dir = env_file("PHM_FEMTO_DIR", state);
  if (dir.empty()) return;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().starts_with("acc_")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const auto& f : files) {
      const auto t = phm::io::read_delimited(f);
      bytes += static_cast<std::size_t>(t.values.size());
      benchmark::DoNotOptimize(t.values.data());
    }
  }
  state.counters["files"] = static_cast<double>(files.size());
  state.counters["values"] = static_cast<double>(bytes);
}

}  // namespace

BENCHMARK(BM_parse_csv_table)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_parse_delimited)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_npy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_femto_folder)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
