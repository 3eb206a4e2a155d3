// phm::lstm extension points of the output: the regression loss (LossFunction) and the output
// head activation (OutputHead), with the built-ins the Loss and Activation enums name.
#ifndef PHM_LSTM_LOSS_HPP
#define PHM_LSTM_LOSS_HPP

#include <phm/core.hpp>

#include <concepts>
#include <string_view>

namespace phm::lstm {

/**
 * @brief A regression loss over a batch of B predictions y against targets t.
 *
 * `loss.value(y, t)` is the loss (a mean over the batch, as PyTorch's reduction='mean');
 * `loss.gradient(y, t)` is ∂value/∂y (B entries, the 1/B included). The contract test
 * tests/lstm/extension_contract_test.cpp checks the gradient against central differences, a zero
 * minimum at y = t and non-negativity for every implementation.
 */
template <class L, class Scalar>
concept LossFunction = requires(const L& loss, const VectorX<Scalar>& y, const VectorX<Scalar>& t) {
  { loss.value(y, t) } -> std::convertible_to<Scalar>;
  { loss.gradient(y, t) } -> std::convertible_to<VectorX<Scalar>>;
};

/// mean (y − t)² (torch.nn.functional.mse_loss); reference scenario default.
struct MseLoss {
  template <class Scalar>
  [[nodiscard]] Scalar value(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    return (y - t).array().square().mean();
  }
  template <class Scalar>
  [[nodiscard]] VectorX<Scalar> gradient(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    return Scalar(2) * (y - t).array() / static_cast<Scalar>(y.size());
  }
};

/// mean |y − t| (l1_loss; gradient sign(y − t)/B, 0 at 0).
struct MaeLoss {
  template <class Scalar>
  [[nodiscard]] Scalar value(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    return (y - t).array().abs().mean();
  }
  template <class Scalar>
  [[nodiscard]] VectorX<Scalar> gradient(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    return (y - t).array().sign() / static_cast<Scalar>(y.size());
  }
};

/// mean of ½d² if |d| <= 1 else |d| − ½ (huber_loss / smooth_l1_loss with delta = beta = 1).
struct HuberLoss {
  template <class Scalar>
  [[nodiscard]] Scalar value(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    const auto d = (y - t).array();
    return (d.abs() <= Scalar(1)).select(Scalar(0.5) * d.square(), d.abs() - Scalar(0.5)).mean();
  }
  template <class Scalar>
  [[nodiscard]] VectorX<Scalar> gradient(const VectorX<Scalar>& y, const VectorX<Scalar>& t) const {
    return (y - t).array().max(Scalar(-1)).min(Scalar(1)) / static_cast<Scalar>(y.size());
  }
};

/**
 * @brief The activation of the dense(1) output layer, y = a(w·h + b).
 *
 * `head.activate(v)` turns the pre-activations v into predictions in place; `head.backpropagate(y,
 * g)` turns g = ∂L/∂y into ∂L/∂(pre-activation) in place, given the predictions y (for the
 * built-ins the derivative is a function of y: σ' = y(1 − y), identity 1). Checked against
 * central differences by the contract test for every implementation.
 */
template <class H, class Scalar>
concept OutputHead = requires(const H& head, VectorX<Scalar>& v, const VectorX<Scalar>& y) {
  { head.name() } -> std::convertible_to<std::string_view>;
  head.activate(v);
  head.backpropagate(y, v);
};

/// y = w·h + b.
struct IdentityHead {
  [[nodiscard]] std::string_view name() const noexcept { return "identity"; }
  template <class Scalar>
  void activate(VectorX<Scalar>&) const noexcept {}
  template <class Scalar>
  void backpropagate(const VectorX<Scalar>&, VectorX<Scalar>&) const noexcept {}
};

/// y = σ(w·h + b) = 1/(1 + e^{−z}), in (0, 1): reference scenario default for the Normalized-RUL.
struct SigmoidHead {
  [[nodiscard]] std::string_view name() const noexcept { return "sigmoid"; }
  template <class Scalar>
  void activate(VectorX<Scalar>& v) const {
    v.array() = (Scalar(1) + (-v.array()).exp()).inverse();
  }
  template <class Scalar>
  void backpropagate(const VectorX<Scalar>& y, VectorX<Scalar>& g) const {
    g.array() *= y.array() * (Scalar(1) - y.array());
  }
};

}  // namespace phm::lstm

#endif  // PHM_LSTM_LOSS_HPP
