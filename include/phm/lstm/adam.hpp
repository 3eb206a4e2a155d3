// phm::lstm::Adam (torch.optim.Adam 1.13, single-tensor path) and clip_grad_norm
// (torch.nn.utils.clip_grad_norm_) over a model's flat parameter/gradient vectors.
#ifndef PHM_LSTM_ADAM_HPP
#define PHM_LSTM_ADAM_HPP

#include <phm/core.hpp>
#include <phm/lstm/detail/option_checks.hpp>
#include <phm/lstm/model.hpp>

#include <cmath>
#include <vector>

namespace phm::lstm {

/// torch.optim.Adam defaults.
struct AdamOptions {
  double learning_rate = 1e-3;  ///< lr (reference scenario: 1e-3)
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;            ///< added after the bias-corrected square root (torch form, not ε-hat)
  double weight_decay = 0.0;    ///< L2 penalty added to the gradient (coupled, as torch Adam; not AdamW)
  bool amsgrad = false;
};

/**
 * @brief Adam exactly as torch 1.13 `_single_tensor_adam` (Kingma & Ba 2015, Algorithm 1, with ε added after the bias-corrected √v as torch does):
 *   t ← t+1;  g ← g + λθ;  m ← β1 m + (1−β1) g;  v ← β2 v + (1−β2) g²;
 *   θ ← θ − (lr / (1−β1^t)) · m / (√v / √(1−β2^t) + ε)     (amsgrad: v replaced by max of all v).
 * Elementwise, so one flat vector behaves as torch's per-tensor states. Scalars (bias
 * corrections, step size) are computed in double, as Python does, then cast to Scalar.
 */
template <class Scalar = double>
class Adam {
 public:
  using Vec = VectorX<Scalar>;

  explicit Adam(const AdamOptions& options = {}) : options_(options) {
    constexpr const char* where = "phm::lstm::Adam";
    detail::check_finite_non_negative(where, "learning_rate", options.learning_rate);
    detail::check_unit_interval(where, "beta1", options.beta1);
    detail::check_unit_interval(where, "beta2", options.beta2);
    detail::check_finite_non_negative(where, "eps", options.eps);
    detail::check_finite_non_negative(where, "weight_decay", options.weight_decay);
  }

  [[nodiscard]] const AdamOptions& options() const noexcept { return options_; }
  [[nodiscard]] long steps() const noexcept { return step_; }
  [[nodiscard]] const Vec& first_moment() const noexcept { return m_; }
  [[nodiscard]] const Vec& second_moment() const noexcept { return v_; }
  /// Forget the moments and the step count.
  void reset() { step_ = 0; m_.resize(0); v_.resize(0); v_max_.resize(0); }

  /// One update of `params` with gradient `grad` (same size; the first call sizes the state).
  void step(Vec& params, const Vec& grad) {
    PHM_CHECK(params.size() == grad.size(), "phm::lstm::Adam::step", "params has ", params.size(),
              " entries but grad has ", grad.size());
    if (m_.size() != params.size()) {
      PHM_CHECK(step_ == 0, "phm::lstm::Adam::step", "parameter count changed from ", m_.size(), " to ",
                params.size());
      m_ = Vec::Zero(params.size());
      v_ = Vec::Zero(params.size());
      if (options_.amsgrad) v_max_ = Vec::Zero(params.size());
    }
    ++step_;
    const auto b1 = static_cast<Scalar>(options_.beta1), b2 = static_cast<Scalar>(options_.beta2);
    const auto one_minus_b1 = static_cast<Scalar>(1.0 - options_.beta1);
    const auto one_minus_b2 = static_cast<Scalar>(1.0 - options_.beta2);
    const double t = static_cast<double>(step_);
    const double bias_correction1 = 1.0 - std::pow(options_.beta1, t);
    const double bias_correction2 = 1.0 - std::pow(options_.beta2, t);
    const auto step_size = static_cast<Scalar>(options_.learning_rate / bias_correction1);
    const auto bc2_sqrt = static_cast<Scalar>(std::sqrt(bias_correction2));
    const auto eps = static_cast<Scalar>(options_.eps);
    if (options_.weight_decay != 0.0) {
      const Vec g = grad + static_cast<Scalar>(options_.weight_decay) * params;
      update(params, g, b1, b2, one_minus_b1, one_minus_b2, step_size, bc2_sqrt, eps);
    } else {
      update(params, grad, b1, b2, one_minus_b1, one_minus_b2, step_size, bc2_sqrt, eps);
    }
  }

 private:
  void update(Vec& params, const Vec& g, Scalar b1, Scalar b2, Scalar one_minus_b1, Scalar one_minus_b2,
              Scalar step_size, Scalar bc2_sqrt, Scalar eps) {
    m_.array() = m_.array() * b1 + g.array() * one_minus_b1;
    v_.array() = v_.array() * b2 + g.array().square() * one_minus_b2;
    if (options_.amsgrad) {
      v_max_ = v_max_.cwiseMax(v_);
      params.array() -= step_size * m_.array() / (v_max_.array().sqrt() / bc2_sqrt + eps);
    } else {
      params.array() -= step_size * m_.array() / (v_.array().sqrt() / bc2_sqrt + eps);
    }
  }

  AdamOptions options_;
  long step_ = 0;
  Vec m_, v_, v_max_;
};

/**
 * @brief torch.nn.utils.clip_grad_norm_(parameters, max_norm) with norm_type 2 (Pascanu, Mikolov & Bengio 2013, global norm clipping):
 *        total = ‖(‖g_1‖, …, ‖g_k‖)‖ over the tensors of `info`; every gradient is multiplied by
 *        min(max_norm / (total + 1e-6), 1). Returns the pre-clip total norm.
 *
 * A non-finite total leaves `grad` unchanged and is returned as is: the caller decides (the
 * trainer stops, where torch would silently poison the weights). max_norm <= 0 only measures.
 */
template <class Scalar>
double clip_grad_norm(VectorX<Scalar>& grad, const std::vector<ParameterInfo>& info, double max_norm) {
  double sum_sq = 0.0;
  for (const auto& p : info) {
    const double n = static_cast<double>(grad.segment(p.offset, p.rows * p.cols).norm());
    sum_sq += n * n;
  }
  const double total = std::sqrt(sum_sq);
  if (!std::isfinite(total) || max_norm <= 0.0) return total;
  const double coef = std::min(max_norm / (total + 1e-6), 1.0);
  grad *= static_cast<Scalar>(coef);
  return total;
}

}  // namespace phm::lstm

#endif  // PHM_LSTM_ADAM_HPP
