// Benchmarks of phm::gmm: EM iterations and score_samples on 100,000 x 8 data, K = 4, full.
//
// With PHM_GMM_BENCH_DIR set, the data (X.csv, columns x0..x7) and the start (init.json) are
// read from there, so bench/peers/gmm_peer.py can give scikit-learn exactly the same inputs;
// with PHM_GMM_BENCH_OUT set, the final lower bound of every EM case is written there as JSON.
// Otherwise the data are drawn here from a seeded 4-component mixture.
#include <benchmark/benchmark.h>

#include <phm/gmm.hpp>
#include <phm/io.hpp>

#include <cstdlib>
#include <map>
#include <string>

namespace {

struct Inputs {
  phm::Matrix X;
  phm::gmm::GaussianMixture start;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r;
    if (const char* dir = std::getenv("PHM_GMM_BENCH_DIR")) {
      std::vector<std::string> names;
      for (int j = 0; j < 8; ++j) names.push_back("x" + std::to_string(j));
      r.X = phm::io::read_csv(std::string(dir) + "/X.csv").matrix(names);
      r.start = phm::gmm::GaussianMixture::from_json(phm::io::read_json(std::string(dir) + "/init.json"));
      return r;
    }
    const phm::Index K = 4, d = 8;
    phm::Rng rng(42);
    phm::Matrix means(K, d);
    std::vector<phm::Matrix> cov;
    for (phm::Index k = 0; k < K; ++k) {
      for (phm::Index j = 0; j < d; ++j) means(k, j) = 3.0 * phm::standard_normal(rng);
      phm::Matrix A(d, d);
      for (phm::Index i = 0; i < A.size(); ++i) A.data()[i] = 0.3 * phm::standard_normal(rng);
      cov.push_back(A * A.transpose() + 0.1 * phm::Matrix::Identity(d, d));
    }
    const phm::gmm::GaussianMixture truth(phm::gmm::CovarianceType::full, phm::Vector::Constant(K, 0.25), means, cov);
    r.X = truth.sample(100000, 7).X;
    phm::Matrix m0 = means.array() + 0.5;
    std::vector<phm::Matrix> c0(static_cast<std::size_t>(K), phm::Matrix::Identity(d, d));
    r.start = phm::gmm::GaussianMixture(phm::gmm::CovarianceType::full, phm::Vector::Constant(K, 0.25), m0, c0);
    return r;
  }();
  return in;
}

std::map<std::string, double>& final_bounds() {
  static std::map<std::string, double> m;
  return m;
}

/// fit() from the shared start with tol = 0: range(0) EM iterations on range(1) threads.
/// bench/peers/gmm_peer.py takes (t(11) − t(1)) / 10 as the time of one iteration.
void BM_EmIterations(benchmark::State& state) {
  const Inputs& in = inputs();
  phm::gmm::FitOptions o;
  o.n_components = in.start.n_components();
  o.covariance_type = in.start.covariance_type();
  o.init = phm::gmm::InitMethod::user;
  o.initial = in.start;
  o.tol = 0.0;
  o.max_iter = state.range(0);
  o.threads = static_cast<unsigned>(state.range(1));
  double bound = 0;
  for (auto _ : state) {
    auto r = phm::gmm::fit(in.X, o);
    bound = r.lower_bound;
    benchmark::DoNotOptimize(r.model.weights().data());
  }
  final_bounds()["em/" + std::to_string(state.range(0)) + "/" + std::to_string(state.range(1))] = bound;
  if (const char* out = std::getenv("PHM_GMM_BENCH_OUT")) {
    nlohmann::json j(final_bounds());
    phm::io::write_json(out, j);
  }
}
BENCHMARK(BM_EmIterations)->Args({1, 1})->Args({11, 1})->Args({1, 2})->Args({11, 2})->Unit(benchmark::kMillisecond);

/// score_samples throughput (items = samples) on range(0) threads.
void BM_ScoreSamples(benchmark::State& state) {
  const Inputs& in = inputs();
  const auto threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    phm::Vector ll = in.start.score_samples(in.X, threads);
    benchmark::DoNotOptimize(ll.data());
  }
  state.SetItemsProcessed(state.iterations() * in.X.rows());
}
BENCHMARK(BM_ScoreSamples)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
