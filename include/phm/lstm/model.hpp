// phm::lstm::Model — stacked LSTM (PyTorch nn.LSTM semantics) + dense(1) head, with exact
// backpropagation through time over mini-batches of variable-length sequences.
#ifndef PHM_LSTM_MODEL_HPP
#define PHM_LSTM_MODEL_HPP

#include <phm/core.hpp>
#include <phm/lstm/loss.hpp>
#include <phm/lstm/sequence_set.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace phm::lstm {

/// Activation of the dense output layer, by name (the built-in OutputHead types of loss.hpp).
enum class Activation {
  identity,  ///< IdentityHead: y = w·h + b
  sigmoid,   ///< SigmoidHead: y = σ(w·h + b), in (0, 1): reference scenario default for the Normalized-RUL target
};

/// Regression loss by name (the built-in LossFunction types of loss.hpp), averaged over the batch
/// (PyTorch reduction='mean').
enum class Loss {
  mse,    ///< MseLoss: mean (y − t)² (reference scenario default; torch.nn.functional.mse_loss)
  mae,    ///< MaeLoss: mean |y − t| (l1_loss; gradient sign(y − t), 0 at 0)
  huber,  ///< HuberLoss: mean of ½d² if |d| <= 1 else |d| − ½ (huber_loss / smooth_l1_loss with delta = beta = 1)
};

namespace detail {

/// The output head a Model holds, type-erased so that the compiled Model accepts any OutputHead.
template <class Scalar>
struct AnyHeadBase {
  virtual ~AnyHeadBase() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  virtual void activate(VectorX<Scalar>& v) const = 0;
  virtual void backpropagate(const VectorX<Scalar>& y, VectorX<Scalar>& g) const = 0;
};

template <class Scalar, class H>
struct AnyHead final : AnyHeadBase<Scalar> {
  explicit AnyHead(H h) : head(std::move(h)) {}
  [[nodiscard]] std::string_view name() const override { return head.name(); }
  void activate(VectorX<Scalar>& v) const override { head.activate(v); }
  void backpropagate(const VectorX<Scalar>& y, VectorX<Scalar>& g) const override { head.backpropagate(y, g); }
  H head;
};

}  // namespace detail

/// Architecture (reference scenario defaults except input_size, which the data fix).
struct ModelConfig {
  Index input_size = 0;   ///< features per frame (F)
  Index hidden_size = 32; ///< LSTM units per layer (H)
  Index num_layers = 1;   ///< stacked LSTM layers
  Activation output_activation = Activation::sigmoid;
};

/// One named tensor inside the flat parameter vector; shape is PyTorch's (rows, cols),
/// stored column-major (so `Model::parameter(name)` is directly the torch matrix).
struct ParameterInfo {
  std::string name;  ///< state_dict name, e.g. "lstm.weight_ih_l0", "head.bias"
  Index rows = 0;
  Index cols = 1;    ///< 1 for a bias vector (torch shape (rows,))
  Index offset = 0;  ///< position in the flat vector
};

/// A time-major mini-batch. Column t·size + b of `inputs` is frame t of sample b.
template <class Scalar>
struct Batch {
  Index steps = 0;                ///< T: frames of the longest sequence in the batch
  Index size = 0;                 ///< B: sequences in the batch
  MatrixX<Scalar> inputs;         ///< F x (T·B); frames past a sequence's end are zero
  std::vector<Index> lengths;     ///< per sample; empty when every sequence has T frames
  VectorX<Scalar> targets;        ///< B
};

/// Gather sequences `indices[first, first + count)` of `set` into `batch` (reusing its storage).
template <class Scalar>
void make_batch(const SequenceSet& set, const std::vector<Index>& indices, std::size_t first, std::size_t count,
                Batch<Scalar>& batch);

/// Scratch memory of forward/backward passes; reuse one per thread to avoid allocations.
template <class Scalar>
struct Workspace {
  struct Layer {
    MatrixX<Scalar> gates;   // 4H x TB: activated i, f, g, o
    MatrixX<Scalar> cells;   // H x (T+1)B: c_{-1} = 0, c_0 … c_{T-1}
    MatrixX<Scalar> hidden;  // H x (T+1)B: h_{-1} = 0, h_0 … h_{T-1}
    MatrixX<Scalar> tanh_c;  // H x TB
    MatrixX<Scalar> d_gates; // 4H x TB: dL/dz
    MatrixX<Scalar> d_out;   // H x TB: dL/dh_t from above (layer output)
  };
  std::vector<Layer> layers;
  VectorX<Scalar> output;    // B predictions
  MatrixX<Scalar> dh, dc, dh_next, dc_next;
};

/**
 * @brief Stacked LSTM + dense(1) regressor, numerically identical to
 *        `nn.LSTM(F, H, L, batch_first=True)` followed by `nn.Linear(H, 1)` (+ sigmoid) applied
 *        to the last valid step of each sequence (as with pack_padded_sequence).
 *
 * Per layer and step (PyTorch gate order i, f, g, o; two bias vectors, no peepholes):
 *   z = W_ih x_t + b_ih + W_hh h_{t−1} + b_hh,  i = σ(z_i), f = σ(z_f), g = tanh(z_g), o = σ(z_o),
 *   c_t = f ⊙ c_{t−1} + i ⊙ g,  h_t = o ⊙ tanh(c_t);  h_{−1} = c_{−1} = 0.
 * Past a sequence's end its state is carried unchanged, so the head sees h at its last frame.
 * The input projections of all steps are one GEMM (W_ih · X), each step one GEMM (W_hh · H);
 * the backward pass (BPTT, Werbos 1990; docs/lstm.md) accumulates dW_ih, dW_hh with one GEMM each.
 *
 * Parameters live in one flat vector (order = state_dict order: per layer weight_ih, weight_hh,
 * bias_ih, bias_hh; then head.weight, head.bias), which is what Adam and gradient clipping see.
 */
template <class Scalar = double>
class Model {
 public:
  using Mat = MatrixX<Scalar>;
  using Vec = VectorX<Scalar>;

  Model() = default;
  /// PyTorch default initialisation from `seed`: every LSTM tensor U(−1/√H, 1/√H) (reset_parameters),
  /// head weight and bias U(−1/√H, 1/√H) (nn.Linear with fan_in = H); tensors drawn in state_dict
  /// order, each in row-major (torch) element order, from phm::Rng(seed).
  /// @throws phm::invalid_argument if a size is < 1.
  explicit Model(const ModelConfig& config, std::uint64_t seed = default_seed);

  [[nodiscard]] const ModelConfig& config() const noexcept { return config_; }
  [[nodiscard]] Index parameter_count() const noexcept { return params_.size(); }
  [[nodiscard]] const std::vector<ParameterInfo>& parameter_info() const noexcept { return info_; }
  /// The flat parameter vector (see class comment for the order).
  [[nodiscard]] Vec& parameters() noexcept { return params_; }
  [[nodiscard]] const Vec& parameters() const noexcept { return params_; }
  /// Tensor `name` in torch shape. @throws phm::invalid_argument for an unknown name.
  [[nodiscard]] Eigen::Map<Mat> parameter(std::string_view name);
  [[nodiscard]] Eigen::Map<const Mat> parameter(std::string_view name) const;

  /// Forward pass; predictions end up in `ws.output` (B). Keeps what backward() needs.
  void forward(const Batch<Scalar>& batch, Workspace<Scalar>& ws) const;
  /// Loss of the last forward() of `batch`, and its exact gradient w.r.t. every parameter,
  /// written (not accumulated) into `gradient` (resized to parameter_count()).
  Scalar backward(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient, Loss loss = Loss::mse) const;
  /// backward() with any LossFunction (the enum overload calls this with MseLoss, MaeLoss, HuberLoss).
  template <LossFunction<Scalar> L>
  Scalar backward(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient, const L& loss) const {
    check_forwarded(batch, ws);
    const auto value = static_cast<Scalar>(loss.value(ws.output, batch.targets));
    Vec dy = loss.gradient(ws.output, batch.targets);
    backpropagate(batch, ws, dy, gradient);
    return value;
  }
  /// BPTT from ∂L/∂y (`dy`, B entries; overwritten by ∂L/∂(head pre-activation)) of the last
  /// forward() of `batch`: the exact gradient w.r.t. every parameter into `gradient`.
  void backpropagate(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& dy, Vec& gradient) const;
  /// forward() + backward().
  Scalar loss_and_gradient(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient,
                           Loss loss = Loss::mse) const {
    forward(batch, ws);
    return backward(batch, ws, gradient, loss);
  }
  /// forward() + backward() with any LossFunction.
  template <LossFunction<Scalar> L>
  Scalar loss_and_gradient(const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient, const L& loss) const {
    forward(batch, ws);
    return backward(batch, ws, gradient, loss);
  }

  /// Replace the output activation by any OutputHead (the constructor installs the built-in that
  /// config().output_activation names). A user head is not part of the state_dict file and is not
  /// carried by cast(): set it again after load() or cast().
  template <OutputHead<Scalar> H>
  void set_head(H head) {
    head_ = std::make_shared<const detail::AnyHead<Scalar, H>>(std::move(head));
    custom_head_ = true;
  }
  /// Name of the output head ("sigmoid", "identity" or the user head's name).
  [[nodiscard]] std::string_view head_name() const { return head_ ? head_->name() : std::string_view{}; }

  /// Predictions for every sequence of `set`, in order, computed in batches of `batch_size`.
  /// @throws phm::invalid_argument on a feature-count mismatch or batch_size < 1.
  [[nodiscard]] Vector predict(const SequenceSet& set, Index batch_size = 256) const;
  /// Mean loss over `set` (0 sequences: NaN).
  [[nodiscard]] double evaluate(const SequenceSet& set, Loss loss = Loss::mse, Index batch_size = 256) const;

  /// The same model in another scalar type (parameters converted).
  template <class Other>
  [[nodiscard]] Model<Other> cast() const {
    PHM_CHECK(!custom_head_, "phm::lstm::Model::cast", "the model has the user-defined head \"", head_name(),
              "\", which cast() cannot convert: cast, then set_head() on the result");
    Model<Other> out(config_, 0);
    out.parameters() = params_.template cast<Other>();
    return out;
  }

 private:
  void layout();
  [[nodiscard]] const ParameterInfo& find(std::string_view name) const;
  /// backward() needs the forward() of this batch: checks sizes and finite targets.
  void check_forwarded(const Batch<Scalar>& batch, const Workspace<Scalar>& ws) const;
  /// BPTT through layer l (top to bottom): gate gradients over all steps, then the layer's
  /// parameter gradients and the gradient passed to the layer below.
  void backward_layer(Index l, const Batch<Scalar>& batch, Workspace<Scalar>& ws, Vec& gradient) const;
  /// The time loop of backward_layer (Werbos 1990): ∂L/∂z_t for t = T−1 … 0 into layer.d_gates.
  void backward_through_time(Index l, const Batch<Scalar>& batch, Workspace<Scalar>& ws) const;
  Eigen::Map<const Mat> tensor(std::size_t k) const {
    return Eigen::Map<const Mat>(params_.data() + info_[k].offset, info_[k].rows, info_[k].cols);
  }

  ModelConfig config_{};
  std::vector<ParameterInfo> info_;
  Vec params_;
  std::shared_ptr<const detail::AnyHeadBase<Scalar>> head_;
  bool custom_head_ = false;
};

/// Loss value of predictions `y` against targets `t` (means over the entries).
template <class Scalar>
[[nodiscard]] Scalar loss_value(const VectorX<Scalar>& y, const VectorX<Scalar>& t, Loss loss);

extern template class Model<double>;
extern template class Model<float>;
extern template void make_batch<double>(const SequenceSet&, const std::vector<Index>&, std::size_t, std::size_t,
                                        Batch<double>&);
extern template void make_batch<float>(const SequenceSet&, const std::vector<Index>&, std::size_t, std::size_t,
                                       Batch<float>&);
extern template double loss_value<double>(const VectorX<double>&, const VectorX<double>&, Loss);
extern template float loss_value<float>(const VectorX<float>&, const VectorX<float>&, Loss);

}  // namespace phm::lstm

#endif  // PHM_LSTM_MODEL_HPP
