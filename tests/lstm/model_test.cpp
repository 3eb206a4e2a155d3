// phm::lstm::Model: closed forms, finite-difference gradients, masking, PyTorch parity.
#include <phm/io.hpp>
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "torch_json.hpp"

using phm::Index;
using phm::Matrix;
using phm::Vector;
namespace lstm = phm::lstm;

namespace {

// A ragged set of `n` sequences with lengths cycling through `lengths`, values from phm::Rng.
lstm::SequenceSet random_set(Index n, Index features, const std::vector<Index>& lengths, std::uint64_t seed) {
  phm::Rng rng(seed);
  lstm::SequenceSet set(features);
  for (Index k = 0; k < n; ++k) {
    const Index T = lengths[static_cast<std::size_t>(k) % lengths.size()];
    Matrix frames(T, features);
    for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
    set.add(frames, phm::uniform01(rng), 0);
  }
  return set;
}

std::vector<Index> iota(Index n) {
  std::vector<Index> v(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
  return v;
}

// Loss of the whole set as one batch, for finite differences.
double batch_loss(const lstm::Model<double>& model, const lstm::Batch<double>& batch, lstm::Loss loss) {
  lstm::Workspace<double> ws;
  model.forward(batch, ws);
  return lstm::loss_value<double>(ws.output, batch.targets, loss);
}

void check_gradient(Index layers, lstm::Activation activation, lstm::Loss loss, const std::vector<Index>& lengths) {
  lstm::Model<double> model({.input_size = 3, .hidden_size = 4, .num_layers = layers, .output_activation = activation},
                            123);
  const auto set = random_set(5, 3, lengths, 9);
  lstm::Batch<double> batch;
  lstm::make_batch(set, iota(set.size()), 0, static_cast<std::size_t>(set.size()), batch);
  lstm::Workspace<double> ws;
  Vector grad;
  model.loss_and_gradient(batch, ws, grad, loss);
  REQUIRE(grad.size() == model.parameter_count());
  // Central differences: truncation ~h^2 * f''' ~ 1e-10, rounding ~1e-16 / h ~ 1e-11.
  const double h = 1e-5;
  Vector fd(grad.size());
  for (Index p = 0; p < model.parameter_count(); ++p) {
    const double saved = model.parameters()[p];
    model.parameters()[p] = saved + h;
    const double up = batch_loss(model, batch, loss);
    model.parameters()[p] = saved - h;
    const double down = batch_loss(model, batch, loss);
    model.parameters()[p] = saved;
    fd[p] = (up - down) / (2 * h);
  }
  // Relative error below 1e-6, per entry (floored at 1e-4 so that entries near 0 are judged
  // on their absolute error) and over the whole vector.
  for (Index p = 0; p < grad.size(); ++p) {
    const double rel = std::abs(fd[p] - grad[p]) / std::max(std::abs(fd[p]) + std::abs(grad[p]), 1e-4);
    INFO("parameter " << p << " analytic " << grad[p] << " finite difference " << fd[p]);
    REQUIRE(rel < 1e-6);
  }
  REQUIRE((fd - grad).norm() / (fd + grad).norm() < 1e-6);
}

using phm_test::json_matrix;

nlohmann::json reference() {
  return phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/lstm/torch_reference.json");
}

template <class Scalar>
void check_against_torch(const std::string& name, double tol_abs, double tol_rel) {
  const auto doc = reference().at(name);
  const auto& cfg = doc.at("config");
  auto model = lstm::model_from_json<Scalar>(
      {{"format", "phm.lstm"}, {"version", 1}, {"config", cfg}, {"state_dict", doc.at("initial")}});
  lstm::SequenceSet set(cfg.at("input_size").get<Index>());
  const auto targets = doc.at("targets").get<std::vector<double>>();
  for (std::size_t n = 0; n < targets.size(); ++n) set.add(json_matrix(doc.at("inputs")[n]), targets[n]);
  lstm::Batch<Scalar> batch;
  lstm::make_batch(set, iota(set.size()), 0, targets.size(), batch);
  lstm::Workspace<Scalar> ws;
  phm::VectorX<Scalar> grad;
  const Scalar loss = model.loss_and_gradient(batch, ws, grad);
  auto close = [&](double a, double b) { return std::abs(a - b) <= tol_abs + tol_rel * std::abs(b); };
  REQUIRE(close(static_cast<double>(loss), doc.at("loss").get<double>()));
  const auto pred = doc.at("predictions").get<std::vector<double>>();
  for (std::size_t n = 0; n < pred.size(); ++n) REQUIRE(close(static_cast<double>(ws.output[static_cast<Index>(n)]), pred[n]));
  for (const auto& p : model.parameter_info()) {
    const Matrix expected = json_matrix(doc.at("gradients").at(p.name));
    const Matrix got = Eigen::Map<const phm::MatrixX<Scalar>>(grad.data() + p.offset, p.rows, p.cols).template cast<double>();
    REQUIRE(got.rows() == expected.rows());
    REQUIRE(got.cols() == expected.cols());
    for (Index i = 0; i < got.size(); ++i) {
      INFO(p.name << " entry " << i << ": " << got.data()[i] << " vs torch " << expected.data()[i]);
      REQUIRE(close(got.data()[i], expected.data()[i]));
    }
  }
  // Three Adam steps with clip_grad_norm_ on the same batch.
  const auto& a = doc.at("adam");
  lstm::Adam<Scalar> adam({.learning_rate = a.at("lr").get<double>(),
                           .weight_decay = a.value("weight_decay", 0.0),
                           .amsgrad = a.value("amsgrad", false)});
  const auto norms = doc.at("pre_clip_norms").get<std::vector<double>>();
  for (int step = 0; step < 3; ++step) {
    model.loss_and_gradient(batch, ws, grad);
    const double norm = lstm::clip_grad_norm(grad, model.parameter_info(), doc.at("max_norm").get<double>());
    REQUIRE(close(norm, norms[static_cast<std::size_t>(step)]));
    adam.step(model.parameters(), grad);
  }
  for (const auto& p : model.parameter_info()) {
    const Matrix expected = json_matrix(doc.at("after_3_steps").at(p.name));
    const Matrix got = model.parameter(p.name).template cast<double>();
    for (Index i = 0; i < got.size(); ++i) {
      INFO(p.name << " entry " << i << " after 3 steps: " << got.data()[i] << " vs torch " << expected.data()[i]);
      REQUIRE(close(got.data()[i], expected.data()[i]));
    }
  }
}

}  // namespace

TEST_CASE("Model: matches PyTorch forward, gradients and 3 clipped Adam steps (double)", "[lstm][reference]") {
  // Reference from tests/data/lstm/make_reference.py (torch 1.13, float64). Only summation
  // order differs, so 1e-12 absolute + 1e-10 relative is ample and still catches any slip.
  check_against_torch<double>("stacked_ragged", 1e-12, 1e-10);
  check_against_torch<double>("single_identity", 1e-12, 1e-10);
}

TEST_CASE("Model: matches PyTorch in float to single-precision accuracy", "[lstm][reference]") {
  // float32 rounding of O(1) values through ~10 steps and 3 updates: ~1e-6 (notes §1.8).
  check_against_torch<float>("stacked_ragged", 2e-6, 1e-4);
  check_against_torch<float>("single_identity", 2e-6, 1e-4);
}

TEST_CASE("Model: finite-difference gradients of every parameter, 1 layer", "[lstm][gradient]") {
  check_gradient(1, lstm::Activation::sigmoid, lstm::Loss::mse, {4});
  check_gradient(1, lstm::Activation::identity, lstm::Loss::mse, {4, 2, 5});
}

TEST_CASE("Model: finite-difference gradients of every parameter, 2 layers, variable lengths", "[lstm][gradient]") {
  check_gradient(2, lstm::Activation::sigmoid, lstm::Loss::mse, {5, 1, 3});
  check_gradient(2, lstm::Activation::identity, lstm::Loss::huber, {2, 6});
  check_gradient(2, lstm::Activation::sigmoid, lstm::Loss::mae, {3, 4});
}

TEST_CASE("Model: saturated gates give the closed-form output", "[lstm][unit]") {
  // All weights 0; z = b_ih + b_hh = +-40 saturates every gate (exp(-40) ~ 4e-18: exact to rounding).
  // i = g = o = 1, f = 0 -> c_t = 1, h_t = tanh(1) at every step. Identity head with w = (1, 1),
  // b = 0.25 -> y = 2 tanh(1) + 0.25. b_ih and b_hh each carry half, so both must be used.
  const Index H = 2;
  lstm::Model<double> model({.input_size = 3, .hidden_size = H, .num_layers = 1,
                             .output_activation = lstm::Activation::identity});
  model.parameters().setZero();
  Vector half(4 * H);
  half << 20, 20, -20, -20, 20, 20, 20, 20;  // rows i, i, f, f, g, g, o, o
  model.parameter("lstm.bias_ih_l0") = half;
  model.parameter("lstm.bias_hh_l0") = half;
  model.parameter("head.weight").setOnes();
  model.parameter("head.bias")(0, 0) = 0.25;
  lstm::SequenceSet set(3);
  set.add(Matrix::Random(4, 3), 0.0);
  REQUIRE(model.predict(set)[0] == Approx(2 * std::tanh(1.0) + 0.25).epsilon(1e-15));

  // Forget gate saturated open too: c_t = t + 1, so after T = 3 frames h = tanh(3); sigmoid head, b = 0.
  lstm::Model<double> sig({.input_size = 3, .hidden_size = H, .num_layers = 1,
                           .output_activation = lstm::Activation::sigmoid});
  sig.parameters().setZero();
  sig.parameter("lstm.bias_ih_l0").setConstant(20);
  sig.parameter("lstm.bias_hh_l0").setConstant(20);
  sig.parameter("head.weight").setOnes();
  lstm::SequenceSet three(3);
  three.add(Matrix::Random(3, 3), 0.0);
  REQUIRE(sig.predict(three)[0] == Approx(1.0 / (1.0 + std::exp(-2.0 * std::tanh(3.0)))).epsilon(1e-14));
}

TEST_CASE("Model: a ragged batch predicts what each sequence alone predicts", "[lstm][property]") {
  lstm::Model<double> model({.input_size = 2, .hidden_size = 5, .num_layers = 2}, 5);
  const auto set = random_set(7, 2, {3, 7, 1, 5}, 21);
  const Vector together = model.predict(set, 4);
  for (Index n = 0; n < set.size(); ++n) {
    const Vector alone = model.predict(set.subset({n}));
    REQUIRE(std::abs(alone[0] - together[n]) < 1e-14);  // same arithmetic up to GEMM blocking
  }
}

TEST_CASE("Model: PyTorch default initialisation is U(-1/sqrt(H), 1/sqrt(H)) and seeded", "[lstm][unit]") {
  const lstm::Model<double> a({.input_size = 16, .hidden_size = 64}, 42), b({.input_size = 16, .hidden_size = 64}, 42),
      c({.input_size = 16, .hidden_size = 64}, 43);
  REQUIRE(a.parameters() == b.parameters());
  REQUIRE(a.parameters() != c.parameters());
  const double k = 1.0 / 8.0;
  const auto& p = a.parameters();
  REQUIRE(p.maxCoeff() <= k);
  REQUIRE(p.minCoeff() >= -k);
  // n = 4*64*(16+64+2) + 65 = 21057 draws: mean sd k/sqrt(3n) ~ 5e-4; 5 sd bounds.
  const double n = static_cast<double>(p.size());
  REQUIRE(std::abs(p.mean()) < 5 * k / std::sqrt(3 * n));
  const double var = (p.array() - p.mean()).square().mean();
  REQUIRE(std::abs(var - k * k / 3) < 0.03 * k * k / 3);
  REQUIRE(a.parameter_info().front().name == "lstm.weight_ih_l0");
  REQUIRE(a.parameter("lstm.weight_ih_l0").rows() == 256);
  REQUIRE(a.parameter("lstm.weight_ih_l0").cols() == 16);
  REQUIRE(a.parameter("head.weight").cols() == 64);
}

TEST_CASE("Model: bad input is rejected with a clear message", "[lstm][unit]") {
  lstm::Model<double> model({.input_size = 3, .hidden_size = 4});
  lstm::Workspace<double> ws;
  lstm::Batch<double> batch;
  batch.steps = 2;
  batch.size = 1;
  batch.inputs = Matrix::Zero(2, 2);  // wrong feature count
  batch.targets = Vector::Zero(1);
  REQUIRE_THROWS_WITH(model.forward(batch, ws), Catch::Contains("inputs have 2 features but the model expects 3"));
  batch.inputs = Matrix::Zero(3, 2);
  batch.inputs(1, 1) = std::nan("");
  REQUIRE_THROWS_WITH(model.forward(batch, ws), Catch::Contains("non-finite"));
  lstm::Batch<double> empty;
  REQUIRE_THROWS_WITH(model.forward(empty, ws), Catch::Contains("empty batch"));
  const auto wrong = random_set(2, 5, {3}, 1);
  REQUIRE_THROWS_WITH(model.predict(wrong), Catch::Contains("5 features but the model expects 3"));
  REQUIRE_THROWS_AS(lstm::Model<double>({.input_size = 0}), phm::invalid_argument);
  REQUIRE_THROWS_WITH(model.parameter("lstm.weight_xx"), Catch::Contains("unknown parameter"));
}
