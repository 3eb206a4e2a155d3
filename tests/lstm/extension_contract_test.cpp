// The extension points of phm::lstm, one templated contract suite each over every
// implementation (built-ins and a user-defined one written here): LossFunction, OutputHead,
// Optimizer; and train(model, data, optimizer, callbacks...) with callbacks that stop the run.
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string_view>
#include <vector>

using phm::Index;
using phm::Vector;
namespace lstm = phm::lstm;

namespace {

// User loss: mean log cosh(y − t), gradient tanh(y − t)/B (smooth everywhere).
struct LogCoshLoss {
  template <class S>
  S value(const phm::VectorX<S>& y, const phm::VectorX<S>& t) const {
    return (y - t).array().cosh().log().mean();
  }
  template <class S>
  phm::VectorX<S> gradient(const phm::VectorX<S>& y, const phm::VectorX<S>& t) const {
    return (y - t).array().tanh() / static_cast<S>(y.size());
  }
};

// User head: softplus y = log(1 + e^z) > 0, dy/dz = σ(z) = 1 − e^{−y}.
struct SoftplusHead {
  std::string_view name() const { return "softplus"; }
  template <class S>
  void activate(phm::VectorX<S>& v) const {
    v.array() = v.array().exp().log1p();
  }
  template <class S>
  void backpropagate(const phm::VectorX<S>& y, phm::VectorX<S>& g) const {
    g.array() *= S(1) - (-y.array()).exp();
  }
};

// User optimizer: sign descent θ ← θ − lr·sign(g) with lr halved every 10 steps.
struct SignDescent {
  double lr = 0.05;
  long steps = 0;
  void step(Vector& p, const Vector& g) {
    PHM_CHECK(p.size() == g.size(), "SignDescent", "size mismatch");
    p -= lr * std::pow(0.5, static_cast<double>(steps / 10)) * g.array().sign().matrix();
    ++steps;
  }
  void reset() { steps = 0; }
};

static_assert(lstm::LossFunction<lstm::MseLoss, double> && lstm::LossFunction<lstm::MaeLoss, float> &&
              lstm::LossFunction<lstm::HuberLoss, double> && lstm::LossFunction<LogCoshLoss, double>);
static_assert(lstm::OutputHead<lstm::IdentityHead, double> && lstm::OutputHead<lstm::SigmoidHead, float> &&
              lstm::OutputHead<SoftplusHead, double>);
static_assert(lstm::Optimizer<lstm::Adam<double>, double> && lstm::Optimizer<lstm::Sgd<double>, double> &&
              lstm::Optimizer<SignDescent, double>);
static_assert(!lstm::Optimizer<lstm::MseLoss, double>);

lstm::SequenceSet random_set(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  lstm::SequenceSet set(3);
  for (Index k = 0; k < n; ++k) {
    phm::Matrix frames(3 + k % 3, 3);
    for (Index i = 0; i < frames.size(); ++i) frames.data()[i] = phm::standard_normal(rng);
    set.add(frames, 0.3 + 0.4 * std::tanh(frames.col(0).mean()), 0);
  }
  return set;
}

std::vector<Index> iota(Index n) {
  std::vector<Index> v(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
  return v;
}

}  // namespace

TEMPLATE_TEST_CASE("LossFunction contract", "[lstm][contract]", lstm::MseLoss, lstm::MaeLoss, lstm::HuberLoss,
                   LogCoshLoss) {
  const TestType loss{};
  Vector y(5), t(5);
  y << 0.3, -1.7, 2.4, 0.55, -0.2;  // differences avoid the kinks of MAE (0) and Huber (±1)
  t << 0.1, 0.4, -0.3, 0.2, 0.6;
  CHECK(loss.value(y, t) >= 0.0);
  CHECK(loss.value(t, t) == 0.0);
  CHECK(loss.gradient(t, t).cwiseAbs().maxCoeff() == 0.0);
  // ∂value/∂y_i by central differences (h = 1e-6: error ~1e-12 for these smooth pieces).
  const Vector g = loss.gradient(y, t);
  REQUIRE(g.size() == y.size());
  for (Index i = 0; i < y.size(); ++i) {
    Vector up = y, down = y;
    up[i] += 1e-6;
    down[i] -= 1e-6;
    CHECK(std::abs(g[i] - (loss.value(up, t) - loss.value(down, t)) / 2e-6) <= 1e-9);
  }
  // float agrees with double to float precision.
  const phm::VectorX<float> yf = y.cast<float>(), tf = t.cast<float>();
  CHECK(std::abs(static_cast<double>(loss.value(yf, tf)) - loss.value(y, t)) <= 1e-6 * (1.0 + loss.value(y, t)));
}

TEST_CASE("LossFunction: the Loss enum is the built-in structs, bit for bit", "[lstm][contract]") {
  Vector y = Vector::LinSpaced(7, -2.0, 2.5), t = Vector::LinSpaced(7, 0.3, -0.9);
  CHECK(lstm::loss_value<double>(y, t, lstm::Loss::mse) == lstm::MseLoss{}.value(y, t));
  CHECK(lstm::loss_value<double>(y, t, lstm::Loss::mae) == lstm::MaeLoss{}.value(y, t));
  CHECK(lstm::loss_value<double>(y, t, lstm::Loss::huber) == lstm::HuberLoss{}.value(y, t));
}

TEMPLATE_TEST_CASE("OutputHead contract", "[lstm][contract]", lstm::IdentityHead, lstm::SigmoidHead, SoftplusHead) {
  const TestType head{};
  CHECK(!std::string_view(head.name()).empty());
  Vector z(6);
  z << -3.0, -0.7, 0.0, 0.2, 1.5, 4.0;
  Vector y = z;
  head.activate(y);
  CHECK(y.allFinite());
  // backpropagate(y, g) multiplies g by dy/dz: compare with central differences of activate.
  Vector g = Vector::LinSpaced(6, 0.5, 2.0);
  const Vector g0 = g;
  head.backpropagate(y, g);
  for (Index i = 0; i < z.size(); ++i) {
    Vector up = z.segment(i, 1).array() + 1e-6, down = z.segment(i, 1).array() - 1e-6;
    head.activate(up);
    head.activate(down);
    const double slope = (up[0] - down[0]) / 2e-6;
    CHECK(std::abs(g[i] - g0[i] * slope) <= 1e-8);
  }
}

TEST_CASE("OutputHead: a user head in the model, exact gradient; cast refuses to drop it", "[lstm][contract]") {
  lstm::Model<double> model({.input_size = 3, .hidden_size = 4, .num_layers = 2}, 11);
  CHECK(model.head_name() == "sigmoid");
  model.set_head(SoftplusHead{});
  CHECK(model.head_name() == "softplus");
  const auto set = random_set(6, 5);
  lstm::Batch<double> batch;
  lstm::make_batch(set, iota(set.size()), 0, static_cast<std::size_t>(set.size()), batch);
  lstm::Workspace<double> ws;
  Vector grad;
  const LogCoshLoss loss;
  model.loss_and_gradient(batch, ws, grad, loss);
  CHECK((ws.output.array() > 0.0).all());  // softplus outputs
  const auto batch_loss = [&] {
    lstm::Workspace<double> w2;
    model.forward(batch, w2);
    return loss.value(w2.output, batch.targets);
  };
  double worst = 0.0;
  for (Index p = 0; p < model.parameter_count(); p += 7) {
    const double saved = model.parameters()[p];
    model.parameters()[p] = saved + 1e-5;
    const double up = batch_loss();
    model.parameters()[p] = saved - 1e-5;
    const double down = batch_loss();
    model.parameters()[p] = saved;
    worst = std::max(worst, std::abs(grad[p] - (up - down) / 2e-5));
  }
  CHECK(worst <= 1e-9);  // central differences: truncation ~1e-10·f''', rounding ~1e-11
  CHECK_THROWS_WITH(model.cast<float>(), Catch::Contains("user-defined head \"softplus\""));
}

TEMPLATE_TEST_CASE("Optimizer contract", "[lstm][contract]", lstm::Adam<double>, lstm::Sgd<double>, SignDescent) {
  // f(θ) = ½ Σ a_i θ_i², ∇f = a ⊙ θ: every optimizer (at its default settings) must at least
  // halve f in 2000 steps from θ0.
  const Vector a = (Vector(4) << 1.0, 3.0, 0.5, 2.0).finished();
  const Vector theta0 = (Vector(4) << 1.0, -2.0, 0.7, 0.3).finished();
  const auto f = [&](const Vector& th) { return 0.5 * (a.array() * th.array().square()).sum(); };
  const auto run = [&](TestType& opt, int steps) {
    Vector th = theta0;
    for (int s = 0; s < steps; ++s) {
      const Vector g = a.cwiseProduct(th);
      opt.step(th, g);
    }
    return th;
  };
  TestType opt{};
  const Vector after = run(opt, 2000);
  CHECK(f(after) < 0.5 * f(theta0));
  TestType fresh{};
  CHECK(run(fresh, 2000) == after);  // deterministic
  opt.reset();
  CHECK(run(opt, 2000) == after);    // reset() forgets every state
  Vector p = Vector::Zero(3);
  CHECK_THROWS_AS(opt.step(p, Vector::Zero(2)), phm::invalid_argument);
}

TEST_CASE("Sgd: torch.optim.SGD recurrences, by hand", "[lstm][unit]") {
  // Plain: θ_t = (1 − lr·a)^t θ0 on ½aθ².
  lstm::Sgd<double> plain({.learning_rate = 0.1});
  Vector th = Vector::Constant(1, 2.0);
  for (int s = 0; s < 5; ++s) plain.step(th, Vector::Constant(1, 3.0 * th[0]));
  CHECK(std::abs(th[0] - 2.0 * std::pow(1.0 - 0.3, 5)) <= 1e-15);
  // Momentum 0.9, dampening 0.1, weight decay 0.01, Nesterov off, then on (dampening 0).
  for (const bool nesterov : {false, true}) {
    const double mu = 0.9, tau = nesterov ? 0.0 : 0.1, wd = 0.01, lr = 0.05;
    lstm::Sgd<double> sgd({.learning_rate = lr, .momentum = mu, .dampening = tau, .weight_decay = wd, .nesterov = nesterov});
    Vector x = Vector::Constant(1, 1.5);
    double ref = 1.5, buf = 0.0;
    for (int s = 0; s < 6; ++s) {
      const double grad = 2.0 * ref;
      double d = grad + wd * ref;
      buf = s == 0 ? d : mu * buf + (1.0 - tau) * d;
      d = nesterov ? d + mu * buf : buf;
      ref -= lr * d;
      sgd.step(x, Vector::Constant(1, 2.0 * x[0]));
    }
    CHECK(std::abs(x[0] - ref) <= 1e-15);
  }
  CHECK_THROWS_WITH(lstm::Sgd<double>({.momentum = 0.0, .nesterov = true}), Catch::Contains("nesterov"));
  CHECK_THROWS_AS(lstm::Sgd<double>({.learning_rate = -1.0}), phm::invalid_argument);
}

TEST_CASE("train(model, data, optimizer, callbacks...): the reference trainer is this loop, bit for bit",
          "[lstm][contract]") {
  const auto tr = random_set(40, 1), va = random_set(12, 2);
  lstm::TrainOptions options;
  options.max_epochs = 25;
  options.batch_size = 8;
  options.patience = 3;
  options.adam.learning_rate = 0.02;
  std::vector<std::size_t> seen;
  options.on_epoch = [&](const lstm::EpochReport& r) { seen.push_back(r.epoch); };
  lstm::Model<double> a({.input_size = 3, .hidden_size = 5}, 3);
  const lstm::TrainResult ra = lstm::train(a, tr, va, options);

  lstm::Model<double> b({.input_size = 3, .hidden_size = 5}, 3);
  lstm::Adam<double> adam(options.adam);
  std::vector<std::size_t> seen_b;
  const lstm::TrainResult rb = lstm::train(
      b, lstm::TrainingData<>{.train = tr, .validation = va, .loop = {.max_epochs = 25, .batch_size = 8}}, adam,
      lstm::EarlyStopping(3), [&](const lstm::EpochReport& r) { seen_b.push_back(r.epoch); });
  CHECK(a.parameters() == b.parameters());
  REQUIRE(ra.history.size() == rb.history.size());
  for (std::size_t e = 0; e < ra.history.size(); ++e) {
    CHECK(ra.history[e].train_loss == rb.history[e].train_loss);
    CHECK(ra.history[e].validation_loss == rb.history[e].validation_loss);
    CHECK(ra.history[e].improved == rb.history[e].improved);
  }
  CHECK(ra.best_epoch == rb.best_epoch);
  CHECK(ra.reason == rb.reason);
  CHECK(seen == seen_b);
  CHECK(seen.size() == ra.history.size());
}

TEST_CASE("train: a user lambda, a user loss and a user optimizer; callbacks stop the run", "[lstm][contract]") {
  const auto tr = random_set(30, 4);
  lstm::Model<double> model({.input_size = 3, .hidden_size = 4, .output_activation = lstm::Activation::identity}, 8);
  SignDescent sign;
  struct Counter {
    int begins = 0, epochs = 0, ends = 0;
    void on_begin(lstm::TrainState<double>&) { ++begins; }
    void on_epoch(lstm::EpochReport&, lstm::TrainState<double>&) { ++epochs; }
    void on_end(lstm::TrainState<double>& s) { ends += static_cast<int>(s.result.history.size()); }
  } counter;
  double first = 0.0, last = 0.0;
  const auto r = lstm::train(model, lstm::TrainingData<LogCoshLoss>{.train = tr, .loss = LogCoshLoss{}, .loop = {.max_epochs = 50}},
                             sign, counter, [&](const lstm::EpochReport& e) {
                               if (e.epoch == 1) first = e.train_loss;
                               last = e.train_loss;
                               return e.epoch == 7;  // stop after epoch 7
                             });
  CHECK(r.reason == lstm::StopReason::callback);
  CHECK(r.history.size() == 7);
  CHECK(r.best_epoch == 7);
  CHECK(counter.begins == 1);
  CHECK(counter.epochs == 7);  // the stopping epoch is still seen by every callback
  CHECK(counter.ends == 7);
  CHECK(last < first);
  // Plain SGD with the reference loss and no callback runs every epoch.
  lstm::Sgd<double> sgd({.learning_rate = 0.05, .momentum = 0.9});
  const auto r2 = lstm::train(model, lstm::TrainingData<>{.train = tr, .loop = {.max_epochs = 4}}, sgd);
  CHECK(r2.reason == lstm::StopReason::max_epochs);
  CHECK(r2.history.size() == 4);
  CHECK(std::isnan(r2.history[0].validation_loss));
}
