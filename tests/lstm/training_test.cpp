// phm::lstm: Adam, clip_grad_norm, trainer, JSON, sequences.
#include <phm/io.hpp>
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using phm::Index;
using phm::Matrix;
using phm::Vector;
namespace lstm = phm::lstm;

TEST_CASE("Adam: first steps equal the hand-computed torch update", "[lstm][unit]") {
  // Two parameters, gradients (0.5, -2) then (0.1, 1), lr 0.1. By hand (torch form, eps after sqrt):
  // step 1: m = 0.1 g, v = 0.001 g^2, m^ = g, sqrt(v^) = |g| -> theta -= 0.1 * g / (|g| + 1e-8).
  lstm::Adam<double> adam({.learning_rate = 0.1});
  Vector theta(2), g(2);
  theta << 1.0, -1.0;
  g << 0.5, -2.0;
  adam.step(theta, g);
  REQUIRE(theta[0] == Approx(1.0 - 0.1 * 0.5 / (0.5 + 1e-8)).epsilon(1e-15));
  REQUIRE(theta[1] == Approx(-1.0 + 0.1 * 2.0 / (2.0 + 1e-8)).epsilon(1e-15));
  // step 2: m = 0.9 m1 + 0.1 g2, v = 0.999 v1 + 0.001 g2^2;
  // theta -= (0.1 / (1 - 0.81)) * m / (sqrt(v) / sqrt(1 - 0.998001) + 1e-8).
  Vector g2(2);
  g2 << 0.1, 1.0;
  const Vector before = theta;
  adam.step(theta, g2);
  for (Index i = 0; i < 2; ++i) {
    const double m = 0.9 * (0.1 * g[i]) + 0.1 * g2[i];
    const double v = 0.999 * (0.001 * g[i] * g[i]) + 0.001 * g2[i] * g2[i];
    const double expected = before[i] - (0.1 / (1 - 0.81)) * m / (std::sqrt(v) / std::sqrt(1 - 0.998001) + 1e-8);
    REQUIRE(theta[i] == Approx(expected).epsilon(1e-14));
  }
  REQUIRE(adam.steps() == 2);
  // The eps-hat variant (ensmallen/Keras) would give 0.1*0.5/(0.5 + 1e-8*sqrt(1e-3)/...) : with a
  // tiny gradient the forms differ visibly; torch's keeps eps outside the bias correction.
  lstm::Adam<double> tiny({.learning_rate = 1.0});
  Vector t1 = Vector::Zero(1), g1 = Vector::Constant(1, 1e-9);
  tiny.step(t1, g1);
  REQUIRE(t1[0] == Approx(-1e-9 / (1e-9 + 1e-8)).epsilon(1e-12));
}

TEST_CASE("clip_grad_norm: global 2-norm over tensors, torch's 1e-6 and pre-clip return", "[lstm][unit]") {
  std::vector<lstm::ParameterInfo> info{{"a", 1, 1, 0}, {"b", 1, 1, 1}};
  Vector g(2);
  g << 3.0, 4.0;
  const double total = lstm::clip_grad_norm(g, info, 1.0);
  REQUIRE(total == Approx(5.0).epsilon(1e-15));
  REQUIRE(g[0] == Approx(3.0 / (5.0 + 1e-6)).epsilon(1e-15));
  REQUIRE(g[1] == Approx(4.0 / (5.0 + 1e-6)).epsilon(1e-15));
  Vector small(2);
  small << 0.3, 0.4;
  lstm::clip_grad_norm(small, info, 1.0);
  REQUIRE(small[0] == 0.3);  // coefficient clamped to 1
  Vector bad(2);
  bad << std::nan(""), 1.0;
  REQUIRE(std::isnan(lstm::clip_grad_norm(bad, info, 1.0)));
  REQUIRE(bad[1] == 1.0);  // left untouched for the caller to decide
}

namespace {

// Synthetic task: the target is a smooth function of the sequence's feature means.
lstm::SequenceSet synthetic(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  lstm::SequenceSet set(3);
  for (Index k = 0; k < n; ++k) {
    Matrix frames(6, 3);
    for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
    const double s = frames.col(0).mean() - 0.5 * frames.col(1).mean();
    set.add(frames, 1.0 / (1.0 + std::exp(-2.0 * s)), 0);
  }
  return set;
}

}  // namespace

TEST_CASE("train: a small synthetic sequence task reaches a low loss, deterministically", "[lstm][property]") {
  const auto train = synthetic(256, 1), val = synthetic(64, 2);
  const double baseline = (val.targets().array() - val.targets().mean()).square().mean();
  lstm::TrainOptions opt;
  opt.max_epochs = 40;
  opt.adam.learning_rate = 1e-2;
  std::size_t calls = 0;
  opt.on_epoch = [&](const lstm::EpochReport& r) { REQUIRE(r.epoch == ++calls); };
  lstm::Model<double> a({.input_size = 3, .hidden_size = 8}, 3);
  const auto ra = lstm::train(a, train, val, opt);
  REQUIRE(calls == ra.history.size());
  // Predicting the mean gives `baseline` (~0.02); the learned model must explain > 90 % of it.
  REQUIRE(ra.best_validation_loss < 0.1 * baseline);
  REQUIRE(a.evaluate(val) == Approx(ra.best_validation_loss).epsilon(1e-12));  // best weights restored
  REQUIRE(ra.history.front().train_loss > ra.history.back().train_loss);

  lstm::Model<double> b({.input_size = 3, .hidden_size = 8}, 3);
  opt.on_epoch = nullptr;
  const auto rb = lstm::train(b, train, val, opt);
  REQUIRE(a.parameters() == b.parameters());  // bitwise: same seed, same result
  REQUIRE(ra.best_epoch == rb.best_epoch);

  lstm::Model<float> f({.input_size = 3, .hidden_size = 8}, 3);
  const auto rf = lstm::train(f, train, val, opt);
  REQUIRE(rf.best_validation_loss < 0.1 * baseline);
}

TEST_CASE("train: early stopping stops after `patience` epochs without improvement", "[lstm][unit]") {
  const auto train = synthetic(64, 4), val = synthetic(32, 5);
  lstm::TrainOptions opt;
  opt.max_epochs = 60;
  opt.patience = 3;
  opt.adam.learning_rate = 0.5;  // far too large: validation loss soon stops improving
  lstm::Model<double> m({.input_size = 3, .hidden_size = 4}, 1);
  const auto r = lstm::train(m, train, val, opt);
  REQUIRE(r.reason == lstm::StopReason::early_stopping);
  REQUIRE(r.history.size() == r.best_epoch + 3);
  REQUIRE(r.best_epoch >= 1);
  REQUIRE(r.history[r.best_epoch - 1].improved);
  REQUIRE(r.history[r.best_epoch - 1].validation_loss == r.best_validation_loss);
  for (std::size_t e = r.best_epoch; e < r.history.size(); ++e) {
    REQUIRE_FALSE(r.history[e].improved);
    REQUIRE(r.history[e].validation_loss >= r.best_validation_loss);
  }
  REQUIRE(m.evaluate(val) == Approx(r.best_validation_loss).epsilon(1e-12));
}

TEST_CASE("train: bad input is rejected", "[lstm][unit]") {
  lstm::Model<double> m({.input_size = 3, .hidden_size = 4});
  REQUIRE_THROWS_WITH(lstm::train(m, lstm::SequenceSet(3), lstm::SequenceSet()), Catch::Contains("training set is empty"));
  const auto wrong = synthetic(4, 1);
  lstm::Model<double> m5({.input_size = 5, .hidden_size = 4});
  REQUIRE_THROWS_WITH(lstm::train(m5, wrong, lstm::SequenceSet()), Catch::Contains("3 features but the model expects 5"));
  lstm::TrainOptions opt;
  opt.batch_size = 0;
  REQUIRE_THROWS_WITH(lstm::train(m, wrong, lstm::SequenceSet(), opt), Catch::Contains("batch_size"));
}

TEST_CASE("state_dict JSON: round trip is exact and bare torch state_dicts load", "[lstm][unit]") {
  const lstm::Model<double> m({.input_size = 3, .hidden_size = 5, .num_layers = 2}, 8);
  const auto doc = lstm::to_json(m);
  REQUIRE(doc.at("state_dict").at("lstm.weight_ih_l1").size() == 20);
  REQUIRE(doc.at("state_dict").at("lstm.weight_ih_l1")[0].size() == 5);
  REQUIRE(doc.at("state_dict").at("head.weight")[0].size() == 5);
  const auto back = lstm::model_from_json<double>(nlohmann::json::parse(doc.dump()));
  REQUIRE(back.parameters() == m.parameters());
  REQUIRE(back.config().num_layers == 2);

  const auto path = std::filesystem::temp_directory_path() / "phm_lstm_roundtrip.json";
  lstm::save(m, path);
  REQUIRE(lstm::load<double>(path).parameters() == m.parameters());
  REQUIRE(lstm::load<float>(path).parameters() == m.parameters().cast<float>());
  std::filesystem::remove(path);

  // A bare state_dict (json.dump of {k: v.tolist()}), architecture inferred, head activation given.
  const auto bare = lstm::model_from_json<double>(doc.at("state_dict"), lstm::Activation::identity);
  REQUIRE(bare.config().input_size == 3);
  REQUIRE(bare.config().hidden_size == 5);
  REQUIRE(bare.config().num_layers == 2);
  REQUIRE(bare.config().output_activation == lstm::Activation::identity);
  REQUIRE(bare.parameters() == m.parameters());

  auto broken = doc;
  broken["state_dict"]["lstm.bias_hh_l0"].erase(0);
  REQUIRE_THROWS_WITH(lstm::model_from_json<double>(broken), Catch::Contains("lstm.bias_hh_l0\" has shape (19)"));
  broken = doc;
  broken["state_dict"].erase("head.bias");
  REQUIRE_THROWS_WITH(lstm::model_from_json<double>(broken), Catch::Contains("no tensor \"head.bias\""));
  broken = doc;
  broken["format"] = "phm.gmm";
  REQUIRE_THROWS_AS(lstm::model_from_json<double>(broken), phm::invalid_argument);
}

TEST_CASE("make_sequences: sliding windows with median or last-window targets", "[lstm][unit]") {
  Matrix frames(13, 2);
  for (Index r = 0; r < 13; ++r) frames.row(r) << static_cast<double>(r), -static_cast<double>(r);
  Vector targets(13);
  targets << 5, 1, 4, 2, 3, 9, 0, 7, 8, 6, 10, 12, 11;
  const auto set = lstm::make_sequences(frames, targets, {.length = 4, .stride = 3}, 7);
  REQUIRE(set.size() == 4);  // starts 0, 3, 6, 9
  REQUIRE(set.length(0) == 4);
  REQUIRE(set.frames(1)(0, 0) == 3.0);
  REQUIRE(set.frames(3)(3, 1) == -12.0);
  REQUIRE(set.target(0) == 3.0);   // median of {5, 1, 4, 2}: (2 + 4) / 2
  REQUIRE(set.target(1) == 2.5);   // median of {2, 3, 9, 0}
  REQUIRE(set.group(2) == 7);
  const auto last = lstm::make_sequences(frames, targets, {.length = 3, .target = lstm::SequenceTarget::last});
  REQUIRE(last.size() == 11);
  REQUIRE(last.target(0) == 4.0);
  REQUIRE(lstm::make_sequences(frames, targets, {.length = 5}).target(0) == 3.0);  // odd count: middle value
  REQUIRE_THROWS_WITH(lstm::make_sequences(frames.topRows(3), targets.head(3)), Catch::Contains("at least"));
  REQUIRE_THROWS_WITH(lstm::make_sequences(frames, targets.head(12)), Catch::Contains("12 entries"));
  Matrix nan = frames;
  nan(2, 1) = std::nan("");
  REQUIRE_THROWS_WITH(lstm::make_sequences(nan, targets), Catch::Contains("non-finite"));
}

TEST_CASE("chronological_split: per group, first 70 % (last 15 % of it validation), last 30 % test",
          "[lstm][unit]") {
  lstm::SequenceSet set(1);
  for (int group = 0; group < 2; ++group)
    for (int k = 0; k < 181; ++k) set.add(Matrix::Constant(1, 1, k), 0.0, group);
  const auto split = lstm::chronological_split(set);
  // 181 sequences: floor(0.7 * 181) = 126 for fitting, floor(0.15 * 126) = 18 of them validation.
  REQUIRE(split.train.size() == 2 * 108);
  REQUIRE(split.validation.size() == 2 * 18);
  REQUIRE(split.test.size() == 2 * 55);
  REQUIRE(split.train[107] == 107);
  REQUIRE(split.validation.front() == 108);
  REQUIRE(split.test.front() == 126);
  REQUIRE(split.test.back() == 361);
  REQUIRE(split.train[108] == 181);  // second group starts its own train part
  const auto sub = set.subset(split.validation);
  REQUIRE(sub.size() == 36);
  REQUIRE(sub.frames(0)(0, 0) == 108.0);
  REQUIRE(sub.group(35) == 1);
  REQUIRE_THROWS_AS(lstm::chronological_split(set, {.train_fraction = 1.5}), phm::invalid_argument);
}

TEST_CASE("train: ragged sequences and 2 layers train, and cast() keeps predictions", "[lstm][property]") {
  // Lengths 3..8 in one set: batches are masked. The target depends on each sequence's own last
  // frame, which the head only sees through the masked state carry (exactness of the masking is
  // checked against torch's pack_padded_sequence and by finite differences in model_test.cpp).
  phm::Rng rng(17);
  lstm::SequenceSet train(2), val(2);
  for (int k = 0; k < 320; ++k) {
    const Index T = 3 + static_cast<Index>(phm::uniform_index(rng, 6));
    Matrix frames(T, 2);
    for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
    const double y = 1.0 / (1.0 + std::exp(-2.0 * frames(T - 1, 0)));
    (k < 256 ? train : val).add(frames, y);
  }
  const double baseline = (val.targets().array() - val.targets().mean()).square().mean();
  lstm::Model<double> model({.input_size = 2, .hidden_size = 8, .num_layers = 2}, 4);
  lstm::TrainOptions opt;
  opt.max_epochs = 40;
  opt.adam.learning_rate = 1e-2;
  const auto r = lstm::train(model, train, val, opt);
  REQUIRE(r.best_validation_loss < 0.1 * baseline);  // explains > 90 % of the variance
  // float copy: same predictions to single precision (|y| <= 1, ~1e-6 rounding through 2 layers).
  const Vector yd = model.predict(val), yf = model.cast<float>().predict(val);
  REQUIRE((yd - yf).cwiseAbs().maxCoeff() < 1e-5);
}
