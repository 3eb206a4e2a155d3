// Benchmarks of phm::features on the reference scenario's size: 200,000 samples of α
// (10 modes × 20 s at 1 kHz), windows of 100 with hop 100, 8 features.
// The "GB" counter (shown as GB=x/s) is input gigabytes (8 bytes per sample) per second: the feature pass is meant to be
// memory-bandwidth bound. bench/peers/features_peer.py times NumPy on identical inputs.
#include <phm/features.hpp>

#include <benchmark/benchmark.h>

namespace {

phm::Vector signal(phm::Index n) {
  phm::Rng rng(phm::default_seed);
  phm::Vector x(n);
  for (phm::Index i = 0; i < n; ++i) x[i] = 3.0 * std::sin(0.0628 * static_cast<double>(i)) + phm::standard_normal(rng);
  return x;
}

void set_bandwidth(benchmark::State& state, phm::Index samples) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * samples);
  state.counters["GB"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(samples) * 8.0 / 1e9, benchmark::Counter::kIsRate);
}

void BM_extract_paper(benchmark::State& state) {
  const phm::Vector x = signal(state.range(0));
  for (auto _ : state) {
    auto fm = phm::features::extract(x);
    benchmark::DoNotOptimize(fm.values.data());
  }
  set_bandwidth(state, x.size());
}
BENCHMARK(BM_extract_paper)->Arg(200000)->Unit(benchmark::kMicrosecond);

void BM_extract_extended(benchmark::State& state) {
  const phm::Vector x = signal(state.range(0));
  const auto set = phm::features::FeatureSet::extended(1000.0);
  for (auto _ : state) {
    auto fm = phm::features::extract(x, {}, set);
    benchmark::DoNotOptimize(fm.values.data());
  }
  set_bandwidth(state, x.size());
}
BENCHMARK(BM_extract_extended)->Arg(200000)->Unit(benchmark::kMicrosecond);

phm::Matrix feature_matrix() {
  return phm::features::Standardizer::fit(phm::features::extract(signal(200000)).values)
      .transform(phm::features::extract(signal(200000)).values);
}

void BM_mahalanobis_fit_and_d2(benchmark::State& state) {
  const phm::Matrix z = feature_matrix();  // 2000 × 8
  for (auto _ : state) {
    const auto m = phm::features::MahalanobisModel::fit(z);
    auto d2 = m.squared_distance(z);
    benchmark::DoNotOptimize(d2.data());
  }
}
BENCHMARK(BM_mahalanobis_fit_and_d2)->Unit(benchmark::kMicrosecond);

void BM_pca_fit_transform(benchmark::State& state) {
  const phm::Matrix z = feature_matrix();
  for (auto _ : state) {
    const auto p = phm::features::Pca::fit(z);
    auto s = p.transform(z);
    benchmark::DoNotOptimize(s.data());
  }
}
BENCHMARK(BM_pca_fit_transform)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
