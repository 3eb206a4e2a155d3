// Definitions of phm::lstm::Model. Explicitly instantiated for float and double in
// src/lstm/model.cpp; include this file only to instantiate another scalar type.
#ifndef PHM_LSTM_MODEL_IMPL_HPP
#define PHM_LSTM_MODEL_IMPL_HPP

#include <phm/lstm/model.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace phm::lstm {

namespace detail {

template <class Derived>
void sigmoid_in_place(Eigen::DenseBase<Derived>&& z) {
  using S = typename Derived::Scalar;
  z.derived().array() = (S(1) + (-z.derived().array()).exp()).inverse();
}

}  // namespace detail

template <class Scalar>
Model<Scalar>::Model(const ModelConfig& config, std::uint64_t seed) : config_(config) {
  constexpr const char* where = "phm::lstm::Model";
  PHM_CHECK(config.input_size >= 1, where, "config.input_size must be >= 1, got ", config.input_size);
  PHM_CHECK(config.hidden_size >= 1, where, "config.hidden_size must be >= 1, got ", config.hidden_size);
  PHM_CHECK(config.num_layers >= 1, where, "config.num_layers must be >= 1, got ", config.num_layers);
  {
    // Before any allocation: parameters 4H(F + H + 2) for layer 1, 4H(2H + 2) for the others, as
    // doubles so huge sizes cannot overflow; training keeps four copies (weights, gradient, Adam m, v).
    const double h = static_cast<double>(config.hidden_size);
    const double params = 4 * h * (static_cast<double>(config.input_size) + h + 2) +
                          (static_cast<double>(config.num_layers) - 1) * 4 * h * (2 * h + 2) + h + 1;
    check_memory(params * 4 * sizeof(Scalar), "phm::lstm::Model: " + std::to_string(config.num_layers) + " layers of " +
                                                  std::to_string(config.hidden_size) + " hidden units",
                 "use fewer hidden units or layers");
  }
  layout();
  if (config.output_activation == Activation::sigmoid) {
    head_ = std::make_shared<const detail::AnyHead<Scalar, SigmoidHead>>(SigmoidHead{});
  } else {
    head_ = std::make_shared<const detail::AnyHead<Scalar, IdentityHead>>(IdentityHead{});
  }
  // PyTorch: LSTM.reset_parameters draws U(-k, k), k = 1/sqrt(H), for every tensor; nn.Linear(H, 1)
  // draws weight and bias from U(-1/sqrt(fan_in), 1/sqrt(fan_in)) with fan_in = H: the same bound.
  Rng rng(seed);
  const double k = 1.0 / std::sqrt(static_cast<double>(config.hidden_size));
  for (const auto& p : info_) {
    Eigen::Map<Mat> m(params_.data() + p.offset, p.rows, p.cols);
    for (Index r = 0; r < p.rows; ++r)
      for (Index c = 0; c < p.cols; ++c) m(r, c) = static_cast<Scalar>(-k + 2.0 * k * uniform01(rng));
  }
}

template <class Scalar>
void Model<Scalar>::layout() {
  const Index H = config_.hidden_size;
  info_.clear();
  Index offset = 0;
  auto add = [&](std::string name, Index rows, Index cols) {
    info_.push_back(ParameterInfo{std::move(name), rows, cols, offset});
    offset += rows * cols;
  };
  for (Index l = 0; l < config_.num_layers; ++l) {
    const std::string s = "_l" + std::to_string(l);
    add("lstm.weight_ih" + s, 4 * H, l == 0 ? config_.input_size : H);
    add("lstm.weight_hh" + s, 4 * H, H);
    add("lstm.bias_ih" + s, 4 * H, 1);
    add("lstm.bias_hh" + s, 4 * H, 1);
  }
  add("head.weight", 1, H);
  add("head.bias", 1, 1);
  params_ = Vec::Zero(offset);
}

template <class Scalar>
const ParameterInfo& Model<Scalar>::find(std::string_view name) const {
  for (const auto& p : info_)
    if (p.name == name) return p;
  std::string known;
  for (const auto& p : info_) known += (known.empty() ? "" : ", ") + p.name;
  ::phm::detail::raise<invalid_argument>("phm::lstm::Model::parameter: unknown parameter \"", name, "\" (known: ", known,
                                  ")");
}

template <class Scalar>
Eigen::Map<typename Model<Scalar>::Mat> Model<Scalar>::parameter(std::string_view name) {
  const auto& p = find(name);
  return Eigen::Map<Mat>(params_.data() + p.offset, p.rows, p.cols);
}

template <class Scalar>
Eigen::Map<const typename Model<Scalar>::Mat> Model<Scalar>::parameter(std::string_view name) const {
  const auto& p = find(name);
  return Eigen::Map<const Mat>(params_.data() + p.offset, p.rows, p.cols);
}

template <class Scalar>
void make_batch(const SequenceSet& set, const std::vector<Index>& indices, std::size_t first, std::size_t count,
                Batch<Scalar>& batch) {
  constexpr const char* where = "phm::lstm::make_batch";
  PHM_CHECK(count >= 1, where, "a batch needs at least one sequence");
  PHM_CHECK(first + count <= indices.size(), where, "batch [", first, ", ", first + count, ") exceeds the ",
            indices.size(), " indices");
  const Index B = static_cast<Index>(count);
  Index T = 0;
  bool ragged = false;
  for (std::size_t k = 0; k < count; ++k) {
    const Index len = set.length(indices[first + k]);
    if (k > 0 && len != T) ragged = true;
    T = std::max(T, len);
  }
  batch.steps = T;
  batch.size = B;
  batch.inputs.resize(set.feature_count(), T * B);
  batch.targets.resize(B);
  batch.lengths.clear();
  if (ragged) {
    batch.inputs.setZero();
    batch.lengths.resize(count);
  }
  for (std::size_t k = 0; k < count; ++k) {
    const Index n = indices[first + k];
    const auto frames = set.frames(n);
    const Index b = static_cast<Index>(k);
    for (Index t = 0; t < frames.rows(); ++t) batch.inputs.col(t * B + b) = frames.row(t).transpose().cast<Scalar>();
    if (ragged) batch.lengths[k] = frames.rows();
    batch.targets[b] = static_cast<Scalar>(set.target(n));
  }
}

template <class Scalar>
void Model<Scalar>::forward(const Batch<Scalar>& batch, Workspace<Scalar>& ws) const {
  constexpr const char* where = "phm::lstm::Model::forward";
  PHM_CHECK(params_.size() > 0, where, "the model has no parameters (default-constructed)");
  PHM_CHECK(batch.size >= 1 && batch.steps >= 1, where, "empty batch (", batch.size, " sequences of ", batch.steps,
            " steps)");
  PHM_CHECK(batch.inputs.rows() == config_.input_size, where, "inputs have ", batch.inputs.rows(),
            " features but the model expects ", config_.input_size);
  PHM_CHECK(batch.inputs.cols() == batch.steps * batch.size, where, "inputs have ", batch.inputs.cols(),
            " columns, expected steps x size = ", batch.steps * batch.size);
  PHM_CHECK(batch.lengths.empty() || static_cast<Index>(batch.lengths.size()) == batch.size, where, "lengths has ",
            batch.lengths.size(), " entries for a batch of ", batch.size);
  for (const Index len : batch.lengths)
    PHM_CHECK(len >= 1 && len <= batch.steps, where, "sequence length ", len, " outside [1, ", batch.steps, "]");
  check_all_finite(batch.inputs.reshaped(), where, "inputs");

  const Index H = config_.hidden_size, T = batch.steps, B = batch.size, L = config_.num_layers;
  ws.layers.resize(static_cast<std::size_t>(L));
  for (Index l = 0; l < L; ++l) {
    auto& layer = ws.layers[static_cast<std::size_t>(l)];
    const auto W_ih = tensor(static_cast<std::size_t>(4 * l));
    const auto W_hh = tensor(static_cast<std::size_t>(4 * l + 1));
    const auto b_ih = tensor(static_cast<std::size_t>(4 * l + 2));
    const auto b_hh = tensor(static_cast<std::size_t>(4 * l + 3));
    layer.gates.resize(4 * H, T * B);
    layer.cells.resize(H, (T + 1) * B);
    layer.hidden.resize(H, (T + 1) * B);
    layer.tanh_c.resize(H, T * B);
    if (l == 0) {
      layer.gates.noalias() = W_ih * batch.inputs;
    } else {
      layer.gates.noalias() = W_ih * ws.layers[static_cast<std::size_t>(l - 1)].hidden.rightCols(T * B);
    }
    layer.gates.colwise() += (b_ih + b_hh).col(0);
    layer.cells.leftCols(B).setZero();
    layer.hidden.leftCols(B).setZero();
    for (Index t = 0; t < T; ++t) {
      auto z = layer.gates.middleCols(t * B, B);
      z.noalias() += W_hh * layer.hidden.middleCols(t * B, B);
      detail::sigmoid_in_place(z.topRows(2 * H));       // i, f
      z.middleRows(2 * H, H).array() = z.middleRows(2 * H, H).array().tanh();  // g
      detail::sigmoid_in_place(z.bottomRows(H));        // o
      auto c = layer.cells.middleCols((t + 1) * B, B);
      c.array() = z.middleRows(H, H).array() * layer.cells.middleCols(t * B, B).array() +
                  z.topRows(H).array() * z.middleRows(2 * H, H).array();
      auto tc = layer.tanh_c.middleCols(t * B, B);
      tc.array() = c.array().tanh();
      auto h = layer.hidden.middleCols((t + 1) * B, B);
      h.array() = z.bottomRows(H).array() * tc.array();
      if (!batch.lengths.empty()) {
        for (Index b = 0; b < B; ++b) {
          if (t < batch.lengths[static_cast<std::size_t>(b)]) continue;
          c.col(b) = layer.cells.col(t * B + b);
          h.col(b) = layer.hidden.col(t * B + b);
        }
      }
    }
  }
  const auto w = tensor(static_cast<std::size_t>(4 * L));
  const Scalar bias = tensor(static_cast<std::size_t>(4 * L + 1))(0, 0);
  ws.output.resize(B);
  ws.output.transpose().noalias() = w * ws.layers.back().hidden.rightCols(B);
  ws.output.array() += bias;
  head_->activate(ws.output);
}

template <class Scalar>
Scalar loss_value(const VectorX<Scalar>& y, const VectorX<Scalar>& t, Loss loss) {
  switch (loss) {
    case Loss::mae: return MaeLoss{}.value(y, t);
    case Loss::huber: return HuberLoss{}.value(y, t);
    case Loss::mse:
    default: return MseLoss{}.value(y, t);
  }
}

template <class Scalar>
Scalar Model<Scalar>::backward(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient, Loss loss) const {
  switch (loss) {
    case Loss::mae: return backward(batch, ws, gradient, MaeLoss{});
    case Loss::huber: return backward(batch, ws, gradient, HuberLoss{});
    case Loss::mse:
    default: return backward(batch, ws, gradient, MseLoss{});
  }
}

template <class Scalar>
void Model<Scalar>::check_forwarded(const Batch<Scalar>& batch, const Workspace<Scalar>& ws) const {
  constexpr const char* where = "phm::lstm::Model::backward";
  const Index B = batch.size;
  PHM_CHECK(static_cast<Index>(ws.layers.size()) == config_.num_layers && ws.output.size() == B &&
                batch.targets.size() == B,
            where, "call forward() on this batch first (targets: ", batch.targets.size(), ", batch: ", B, ")");
  check_all_finite(batch.targets, where, "targets");
}

template <class Scalar>
void Model<Scalar>::backpropagate(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& dy, Vec& gradient) const {
  const Index H = config_.hidden_size, T = batch.steps, B = batch.size, L = config_.num_layers;
  PHM_CHECK(dy.size() == B, "phm::lstm::Model::backpropagate", "dy has ", dy.size(), " entries for a batch of ", B);
  gradient.resize(params_.size());
  head_->backpropagate(ws.output, dy);  // dy is now dL/d(pre-activation)

  // Head: y_pre = w h_last + b.
  const auto h_last = ws.layers.back().hidden.rightCols(B);
  const auto& head_w = info_[static_cast<std::size_t>(4 * L)];
  const auto& head_b = info_[static_cast<std::size_t>(4 * L + 1)];
  Eigen::Map<Mat>(gradient.data() + head_w.offset, 1, H).noalias() = dy.transpose() * h_last.transpose();
  gradient[head_b.offset] = dy.sum();
  const auto w = tensor(static_cast<std::size_t>(4 * L));

  ws.dh.resize(H, B);
  ws.dc.resize(H, B);
  ws.dh_next.resize(H, B);
  ws.dc_next.resize(H, B);
  auto& top = ws.layers.back();
  top.d_out.setZero(H, T * B);
  top.d_out.rightCols(B).noalias() = w.transpose() * dy.transpose();
  for (Index l = L - 1; l >= 0; --l) backward_layer(l, batch, ws, gradient);
}

template <class Scalar>
void Model<Scalar>::backward_through_time(Index l, const Batch<Scalar>& batch, Workspace<Scalar>& ws) const {
  const Index H = config_.hidden_size, T = batch.steps, B = batch.size;
  auto& layer = ws.layers[static_cast<std::size_t>(l)];
  const auto W_hh = tensor(static_cast<std::size_t>(4 * l + 1));
  layer.d_gates.resize(4 * H, T * B);
  ws.dh_next.setZero();
  ws.dc_next.setZero();
  const bool masked = !batch.lengths.empty();
  for (Index t = T - 1; t >= 0; --t) {
    const auto z = layer.gates.middleCols(t * B, B);
    const auto i = z.topRows(H).array();
    const auto f = z.middleRows(H, H).array();
    const auto g = z.middleRows(2 * H, H).array();
    const auto o = z.bottomRows(H).array();
    const auto tc = layer.tanh_c.middleCols(t * B, B).array();
    const auto c_prev = layer.cells.middleCols(t * B, B).array();
    ws.dh = layer.d_out.middleCols(t * B, B) + ws.dh_next;
    ws.dc.array() = ws.dc_next.array() + ws.dh.array() * o * (Scalar(1) - tc.square());
    auto dz = layer.d_gates.middleCols(t * B, B);
    dz.topRows(H).array() = ws.dc.array() * g * i * (Scalar(1) - i);
    dz.middleRows(H, H).array() = ws.dc.array() * c_prev * f * (Scalar(1) - f);
    dz.middleRows(2 * H, H).array() = ws.dc.array() * i * (Scalar(1) - g.square());
    dz.bottomRows(H).array() = ws.dh.array() * tc * o * (Scalar(1) - o);
    if (masked) {
      // Past the end of sequence b nothing happened: no gate gradient, state gradients pass through.
      for (Index b = 0; b < B; ++b) {
        if (t < batch.lengths[static_cast<std::size_t>(b)]) continue;
        dz.col(b).setZero();
        ws.dc.col(b) = ws.dc_next.col(b);
      }
    }
    ws.dh_next.noalias() = W_hh.transpose() * dz;
    ws.dc_next.array() = ws.dc.array() * f;
    if (masked) {
      for (Index b = 0; b < B; ++b) {
        if (t < batch.lengths[static_cast<std::size_t>(b)]) continue;
        ws.dh_next.col(b) = ws.dh.col(b);
        ws.dc_next.col(b) = ws.dc.col(b);
      }
    }
  }
}

template <class Scalar>
void Model<Scalar>::backward_layer(Index l, const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient) const {
  const Index H = config_.hidden_size, T = batch.steps, B = batch.size;
  backward_through_time(l, batch, ws);
  auto& layer = ws.layers[static_cast<std::size_t>(l)];
  const auto k = static_cast<std::size_t>(4 * l);
  // Parameter gradients: one GEMM each over all steps.
  const auto& p_ih = info_[k];
  const auto& p_hh = info_[k + 1];
  Eigen::Map<Mat> dW_ih(gradient.data() + p_ih.offset, p_ih.rows, p_ih.cols);
  Eigen::Map<Mat> dW_hh(gradient.data() + p_hh.offset, p_hh.rows, p_hh.cols);
  if (l == 0) {
    dW_ih.noalias() = layer.d_gates * batch.inputs.transpose();
  } else {
    dW_ih.noalias() = layer.d_gates * ws.layers[static_cast<std::size_t>(l - 1)].hidden.rightCols(T * B).transpose();
  }
  dW_hh.noalias() = layer.d_gates * layer.hidden.leftCols(T * B).transpose();
  const Vec db = layer.d_gates.rowwise().sum();
  gradient.segment(info_[k + 2].offset, 4 * H) = db;
  gradient.segment(info_[k + 3].offset, 4 * H) = db;
  if (l > 0) {
    auto& below = ws.layers[static_cast<std::size_t>(l - 1)];
    below.d_out.resize(H, T * B);
    below.d_out.noalias() = tensor(k).transpose() * layer.d_gates;
  }
}

template <class Scalar>
Vector Model<Scalar>::predict(const SequenceSet& set, Index batch_size) const {
  constexpr const char* where = "phm::lstm::Model::predict";
  PHM_CHECK(batch_size >= 1, where, "batch_size must be >= 1, got ", batch_size);
  PHM_CHECK(set.empty() || set.feature_count() == config_.input_size, where, "sequences have ", set.feature_count(),
            " features but the model expects ", config_.input_size);
  Vector out(set.size());
  std::vector<Index> order(static_cast<std::size_t>(set.size()));
  for (Index n = 0; n < set.size(); ++n) order[static_cast<std::size_t>(n)] = n;
  Batch<Scalar> batch;
  Workspace<Scalar> ws;
  const auto step = static_cast<std::size_t>(batch_size);
  for (std::size_t first = 0; first < order.size(); first += step) {
    const auto count = std::min(step, order.size() - first);
    make_batch(set, order, first, count, batch);
    forward(batch, ws);
    out.segment(static_cast<Index>(first), static_cast<Index>(count)) = ws.output.template cast<double>();
  }
  return out;
}

template <class Scalar>
double Model<Scalar>::evaluate(const SequenceSet& set, Loss loss, Index batch_size) const {
  if (set.empty()) return std::numeric_limits<double>::quiet_NaN();
  const Vector y = predict(set, batch_size);
  return loss_value<double>(y, set.targets(), loss);
}

}  // namespace phm::lstm

#endif  // PHM_LSTM_MODEL_IMPL_HPP
