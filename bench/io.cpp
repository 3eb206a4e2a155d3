// phm::io readers: numeric CSV parse speed (bytes/s), .npy parse, and the FEMTO snapshot
// folder read. The inputs come from bench/peers/io_peer.py (the same files its NumPy peer
// reads) through environment variables, so both sides parse identical bytes:
//   PHM_BENCH_CSV   numeric CSV with a header row      PHM_BENCH_NPY  the same table as .npy
//   PHM_FEMTO_DIR   e.g. /work/data/femto/Learning_set/Bearing1_1 (acc_*.csv, headerless)
#include <phm/features.hpp>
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

/// The acc_*.csv snapshot files of a FEMTO bearing folder, in time order (their names count up).
std::vector<std::filesystem::path> femto_files(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().starts_with("acc_")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void BM_read_femto_folder(benchmark::State& state) {
  const std::string dir = env_file("PHM_FEMTO_DIR", state);
  if (dir.empty()) return;
  const auto files = femto_files(dir);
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

/// The 22 features of FEMTO Bearing1_1 per channel (issue 12's "read + 20 features" goal):
/// time-domain, spectral shape, envelope and bearing energies. The geometry (13 balls, d = 3.5 mm,
/// D = 25.6 mm, the values usually quoted for the PRONOSTIA NSK 6804DD; the challenge document
/// does not give them) and the 1800 rpm shaft only place the bands: the cost does not depend on them.
const std::vector<std::string>& femto_feature_names() {
  static const std::vector<std::string> names = {
      "mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor", "skewness", "kurtosis",
      "shape_factor", "impulse_factor", "clearance_factor", "spectral_centroid", "spectral_spread",
      "spectral_kurtosis", "envelope_rms", "envelope_peak_frequency", "ftf_energy", "bpfo_energy", "bpfi_energy",
      "bsf_energy"};
  return names;
}

/// Read every acc_*.csv of the folder (columns 5, 6: horizontal, vertical acceleration) and
/// compute the 22 features of each 2,560-sample snapshot on both channels in one call.
void BM_femto_read_and_features(benchmark::State& state) {
  const std::string dir = env_file("PHM_FEMTO_DIR", state);
  if (dir.empty()) return;
  const auto files = femto_files(dir);
  phm::features::SpectralOptions o;
  o.sampling_rate = 25600.0;
  o.bearing = phm::features::BearingGeometry{13, 3.5, 25.6, 0.0};
  o.shaft_hz = 30.0;
  for (auto _ : state) {
    phm::Matrix signals;
    phm::Index rows = 0;
    for (const auto& f : files) {
      const auto t = phm::io::read_delimited(f);
      if (signals.rows() == 0) signals.resize(t.values.rows() * static_cast<phm::Index>(files.size()), 2);
      signals.middleRows(rows, t.values.rows()) = t.values.rightCols(2);
      rows += t.values.rows();
    }
    const auto fm = phm::features::extract_channels(signals.topRows(rows), {"h", "v"}, {2560, 2560},
                                                    femto_feature_names(), o);
    benchmark::DoNotOptimize(fm.values.data());
    state.counters["windows"] = static_cast<double>(fm.rows());
    state.counters["features"] = static_cast<double>(fm.cols());
  }
}

}  // namespace

BENCHMARK(BM_femto_read_and_features)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_parse_csv_table)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_parse_delimited)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_npy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_femto_folder)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
