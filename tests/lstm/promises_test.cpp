// Documented trainer behaviours that had no test (include/phm/lstm/trainer.hpp): without a
// validation set the final weights are kept; min_delta decides what counts as an improvement;
// a non-finite gradient skips the step and stops training with its own reason.
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using phm::Index;
using phm::Matrix;
using phm::Vector;
namespace lstm = phm::lstm;

namespace {

lstm::SequenceSet ramp_set(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  lstm::SequenceSet set(2);
  for (Index k = 0; k < n; ++k) {
    Matrix frames(4, 2);
    for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
    set.add(frames, 1.0 / (1.0 + std::exp(-frames(3, 0))), 0);
  }
  return set;
}

}  // namespace

TEST_CASE("train: without a validation set the model keeps the weights of its last epoch", "[lstm][unit]") {
  const auto data = ramp_set(40, 3);
  lstm::Model<double> model({.input_size = 2, .hidden_size = 3}, 11);
  const Vector initial = model.parameters();
  Vector after_last_epoch;
  lstm::TrainOptions opt;
  opt.max_epochs = 3;
  opt.batch_size = 8;
  opt.restore_best = true;  // nothing to restore without validation losses
  opt.on_epoch = [&](const lstm::EpochReport& r) {
    if (r.epoch == 3) after_last_epoch = model.parameters();
  };
  const auto r = lstm::train(model, data, lstm::SequenceSet(), opt);
  REQUIRE(r.history.size() == 3);
  for (const auto& e : r.history) CHECK(std::isnan(e.validation_loss));
  // best_epoch is the epoch whose weights the model holds: without validation the last one
  // (TrainResult::best_epoch in trainer.hpp).
  CHECK(r.best_epoch == 3);
  CHECK(r.reason == lstm::StopReason::max_epochs);
  REQUIRE(after_last_epoch.size() == initial.size());
  CHECK(model.parameters() == after_last_epoch);
  CHECK(model.parameters() != initial);
}

TEST_CASE("train: min_delta larger than any gain stops after patience epochs with the first epoch's weights",
          "[lstm][unit]") {
  const auto train = ramp_set(48, 5), validation = ramp_set(16, 6);
  lstm::TrainOptions opt;
  opt.max_epochs = 20;
  opt.batch_size = 8;
  opt.adam.learning_rate = 1e-2;
  opt.patience = 3;
  opt.min_delta = 10.0;  // a loss of values in (0, 1) cannot drop by 10
  lstm::Model<double> strict({.input_size = 2, .hidden_size = 3}, 11);
  Vector after_first;
  opt.on_epoch = [&](const lstm::EpochReport& r) {
    if (r.epoch == 1) after_first = strict.parameters();
  };
  const auto r = lstm::train(strict, train, validation, opt);
  REQUIRE(r.history.size() == 4);  // epoch 1 improves on +inf, then 3 epochs without improvement
  CHECK(r.history[0].improved);
  for (std::size_t e = 1; e < 4; ++e) CHECK_FALSE(r.history[e].improved);
  CHECK(r.reason == lstm::StopReason::early_stopping);
  CHECK(r.best_epoch == 1);
  CHECK(strict.parameters() == after_first);  // restore_best
  // The same run with min_delta = 0 keeps improving past epoch 4: min_delta made the difference.
  opt.min_delta = 0.0;
  opt.on_epoch = {};
  lstm::Model<double> lenient({.input_size = 2, .hidden_size = 3}, 11);
  const auto l = lstm::train(lenient, train, validation, opt);
  CHECK(l.history.size() > 4);
  CHECK(l.history[0].validation_loss == r.history[0].validation_loss);  // same start, same first epoch
}

TEST_CASE("train: a non-finite gradient skips the step and stops with non_finite_gradient", "[lstm][unit]") {
  const auto data = ramp_set(16, 7);
  lstm::Model<double> model({.input_size = 2, .hidden_size = 3}, 11);
  model.parameters()[0] = std::numeric_limits<double>::quiet_NaN();  // poisons every gradient
  const Vector before = model.parameters();
  lstm::TrainOptions opt;
  opt.max_epochs = 5;
  opt.batch_size = 4;
  const auto r = lstm::train(model, data, lstm::SequenceSet(), opt);
  CHECK(r.reason == lstm::StopReason::non_finite_gradient);
  REQUIRE(r.history.size() == 1);
  CHECK_FALSE(std::isfinite(r.history[0].gradient_norm));
  // The step was skipped: every finite weight is unchanged (the NaN stays NaN).
  for (Index i = 1; i < before.size(); ++i) CHECK(model.parameters()[i] == before[i]);
  CHECK(std::isnan(model.parameters()[0]));
}
