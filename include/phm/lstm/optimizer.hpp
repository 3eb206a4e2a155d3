// phm::lstm optimizers: the Optimizer concept (what train() calls) and plain/momentum SGD as in
// torch.optim.SGD; Adam lives in adam.hpp.
#ifndef PHM_LSTM_OPTIMIZER_HPP
#define PHM_LSTM_OPTIMIZER_HPP

#include <phm/core.hpp>
#include <phm/lstm/adam.hpp>

#include <cmath>
#include <concepts>

namespace phm::lstm {

/**
 * @brief A first-order optimizer over a flat parameter vector.
 *
 * `opt.step(params, grad)` updates `params` in place from the gradient `grad` (same size; the
 * first call may size internal state); `opt.reset()` forgets all state so the next step behaves as
 * the first. train() calls nothing else. The contract test tests/lstm/extension_contract_test.cpp
 * checks, for every implementation, descent on a quadratic, determinism, reset() and the size check.
 */
template <class O, class Scalar>
concept Optimizer = requires(O& opt, VectorX<Scalar>& params, const VectorX<Scalar>& grad) {
  opt.step(params, grad);
  opt.reset();
};

/// torch.optim.SGD defaults (lr has no default there; ours is 1e-2).
struct SgdOptions {
  double learning_rate = 1e-2;  ///< lr
  double momentum = 0.0;        ///< μ; 0 = plain gradient descent
  double dampening = 0.0;       ///< τ
  double weight_decay = 0.0;    ///< λ, L2 penalty added to the gradient
  bool nesterov = false;        ///< Nesterov momentum (Sutskever et al. 2013), needs μ > 0 and τ = 0
};

/**
 * @brief Stochastic gradient descent exactly as torch.optim.SGD (1.13, single-tensor path):
 *   g ← g + λθ;  b ← g at the first step, else b ← μ b + (1 − τ) g;  g ← g + μ b (Nesterov) or b;
 *   θ ← θ − lr·g.   (μ = 0 skips the buffer: θ ← θ − lr·g.)
 */
template <class Scalar = double>
class Sgd {
 public:
  using Vec = VectorX<Scalar>;

  explicit Sgd(const SgdOptions& options = {}) : options_(options) {
    constexpr const char* where = "phm::lstm::Sgd";
    detail::check_finite_non_negative(where, "learning_rate", options.learning_rate);
    detail::check_finite_non_negative(where, "momentum", options.momentum);
    detail::check_finite_non_negative(where, "weight_decay", options.weight_decay);
    check_finite(options.dampening, where, "dampening");
    PHM_CHECK(!options.nesterov || (options.momentum > 0.0 && options.dampening == 0.0), where,
              "nesterov needs momentum > 0 and dampening = 0");
  }

  [[nodiscard]] const SgdOptions& options() const noexcept { return options_; }
  [[nodiscard]] long steps() const noexcept { return step_; }
  void reset() {
    step_ = 0;
    buffer_.resize(0);
  }

  void step(Vec& params, const Vec& grad) {
    PHM_CHECK(params.size() == grad.size(), "phm::lstm::Sgd::step", "params has ", params.size(),
              " entries but grad has ", grad.size());
    PHM_CHECK(step_ == 0 || options_.momentum == 0.0 || buffer_.size() == params.size(), "phm::lstm::Sgd::step",
              "parameter count changed from ", buffer_.size(), " to ", params.size());
    Vec g = grad;
    if (options_.weight_decay != 0.0) g += static_cast<Scalar>(options_.weight_decay) * params;
    if (options_.momentum != 0.0) {
      const auto mu = static_cast<Scalar>(options_.momentum);
      if (step_ == 0) {
        buffer_ = g;
      } else {
        buffer_ = mu * buffer_ + static_cast<Scalar>(1.0 - options_.dampening) * g;
      }
      if (options_.nesterov) g += mu * buffer_;
      else g = buffer_;
    }
    params -= static_cast<Scalar>(options_.learning_rate) * g;
    ++step_;
  }

 private:
  SgdOptions options_;
  long step_ = 0;
  Vec buffer_;
};

}  // namespace phm::lstm

#endif  // PHM_LSTM_OPTIMIZER_HPP
