// phm::lstm benchmarks: one training epoch and inference over 1024 sequences of 10 frames of 64
// features (batch 32, hidden 32 and 128), the sizes of bench/peers/lstm_peer.py's PyTorch runs.
#include <phm/lstm.hpp>

#include <benchmark/benchmark.h>

namespace {

using phm::Index;
namespace lstm = phm::lstm;

constexpr Index kSequences = 1024, kSteps = 10, kFeatures = 64;

const lstm::SequenceSet& data() {
  static const lstm::SequenceSet set = [] {
    phm::Rng rng(1);
    lstm::SequenceSet s(kFeatures);
    phm::Matrix frames(kSteps, kFeatures);
    for (Index n = 0; n < kSequences; ++n) {
      for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
      s.add(frames, phm::uniform01(rng));
    }
    return s;
  }();
  return set;
}

template <class Scalar>
void BM_TrainEpoch(benchmark::State& state) {
  const Index hidden = state.range(0);
  const lstm::Model<Scalar> initial({.input_size = kFeatures, .hidden_size = hidden}, 42);
  lstm::TrainOptions opt;
  opt.max_epochs = 1;
  const lstm::SequenceSet none;
  const auto& set = data();
  for (auto _ : state) {
    auto model = initial;  // every iteration is the first epoch from the same weights (as the peer)
    auto r = lstm::train(model, set, none, opt);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * kSequences);
}

template <class Scalar>
void BM_Predict(benchmark::State& state) {
  const Index hidden = state.range(0);
  const lstm::Model<Scalar> model({.input_size = kFeatures, .hidden_size = hidden}, 42);
  const auto& set = data();
  for (auto _ : state) {
    auto y = model.predict(set, 32);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * kSequences);
}

}  // namespace

BENCHMARK(BM_TrainEpoch<float>)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainEpoch<double>)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict<float>)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict<double>)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
