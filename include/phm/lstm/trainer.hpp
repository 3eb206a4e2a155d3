// phm::lstm::train — mini-batch training with shuffling and gradient clipping, deterministic for
// a seed: the generic train(model, data, optimizer, callbacks...) over any Optimizer, LossFunction
// and callbacks that can stop the run (ensmallen style), and the reference-scenario train(model,
// train, validation, options) — Adam and early stopping — as a thin wrapper around it.
#ifndef PHM_LSTM_TRAINER_HPP
#define PHM_LSTM_TRAINER_HPP

#include <phm/core.hpp>
#include <phm/lstm/adam.hpp>
#include <phm/lstm/loss.hpp>
#include <phm/lstm/model.hpp>
#include <phm/lstm/optimizer.hpp>
#include <phm/lstm/sequence_set.hpp>

#include <cstddef>
#include <cstdint>
#include <concepts>
#include <functional>
#include <limits>
#include <vector>

namespace phm::lstm {

/// One epoch's figures, passed to TrainOptions::on_epoch and kept in TrainResult::history.
struct EpochReport {
  std::size_t epoch = 0;          ///< 1-based
  double train_loss = 0.0;        ///< mean of the batch losses weighted by batch size (weights changing during the epoch)
  double validation_loss = std::numeric_limits<double>::quiet_NaN();  ///< after the epoch; NaN without validation set
  double gradient_norm = 0.0;     ///< mean pre-clip global gradient norm over the epoch's batches
  bool improved = false;          ///< validation loss improved by more than min_delta (new best weights)
};

/// Why training stopped.
enum class StopReason {
  max_epochs,             ///< ran every epoch
  early_stopping,         ///< no validation improvement for `patience` epochs
  non_finite_gradient,    ///< a gradient norm was NaN/Inf: the step was skipped and training stopped
  callback,               ///< a user callback asked to stop
};

/// Trainer settings (defaults: reference scenario "CWT–LSTM"; patience and min_delta are ours).
struct TrainOptions {
  std::size_t max_epochs = 60;     ///< reference scenario: at most 60 epochs
  Index batch_size = 32;           ///< reference scenario: 32; the last batch of an epoch may be smaller (drop_last=False)
  AdamOptions adam{};              ///< reference scenario: Adam, lr 1e-3, torch defaults otherwise
  double clip_norm = 1.0;          ///< reference scenario: clip_grad_norm_ at 1.0; <= 0 disables clipping
  Loss loss = Loss::mse;           ///< reference scenario: MSE
  bool shuffle = true;             ///< reshuffle the training set every epoch
  std::uint64_t seed = default_seed;  ///< shuffling stream (reference scenario: 42); the model's initialisation has its own seed
  std::size_t patience = 10;       ///< our choice: epochs without improvement before stopping (0 = never stop early)
  double min_delta = 0.0;          ///< an improvement must lower the best validation loss by more than this
  bool restore_best = true;        ///< end with the weights of the best validation epoch
  /// Called after every epoch, from the calling thread.
  std::function<void(const EpochReport&)> on_epoch{};
};

struct TrainResult {
  std::vector<EpochReport> history;
  /// Epoch whose weights the model holds: the best validation epoch when EarlyStopping restored
  /// it (a validation set and restore_best), otherwise the last epoch run, also without a
  /// validation set (0 only if no epoch ran).
  std::size_t best_epoch = 0;
  double best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  StopReason reason = StopReason::max_epochs;
};

/**
 * @brief The reference-scenario trainer: train(model, data, Adam(options.adam), EarlyStopping,
 *        options.on_epoch) with the loss options.loss. Train `model` in place on `train`
 *        (validation optional: pass an empty set to disable early stopping), the PyTorch loop: per epoch optionally shuffle (Fisher–Yates with
 *        phm::Rng(seed), one stream over all epochs), then per batch forward, loss, BPTT,
 *        clip_grad_norm_(clip_norm), Adam step; then the validation loss.
 *
 * Without a validation set the model keeps its final weights. The result is the same for the
 * same inputs, options and initial weights (single-threaded, no reduction-order dependence).
 * @throws phm::invalid_argument on an empty training set, a feature-count mismatch, or
 *         batch_size < 1.
 */
template <class Scalar>
TrainResult train(Model<Scalar>& model, const SequenceSet& train, const SequenceSet& validation,
                  const TrainOptions& options = {});

extern template TrainResult train<double>(Model<double>&, const SequenceSet&, const SequenceSet&,
                                          const TrainOptions&);
extern template TrainResult train<float>(Model<float>&, const SequenceSet&, const SequenceSet&, const TrainOptions&);


// ---- the generic loop ---------------------------------------------------------------------

/// Settings of the training loop itself (defaults: the reference scenario, as TrainOptions).
struct LoopOptions {
  std::size_t max_epochs = 60;        ///< at most this many epochs
  Index batch_size = 32;              ///< the last batch of an epoch may be smaller (drop_last=False)
  double clip_norm = 1.0;             ///< clip_grad_norm_ bound; <= 0 disables clipping
  bool shuffle = true;                ///< reshuffle the training set every epoch
  std::uint64_t seed = default_seed;  ///< shuffling stream
};

/// An empty SequenceSet (the default "no validation set").
[[nodiscard]] const SequenceSet& no_sequences();

/// What train() learns from: the sequences, the loss (any LossFunction for Scalar and double) and
/// the loop settings. `TrainingData{.train = a, .validation = b, .loss = HuberLoss{}}` deduces L.
template <class L = MseLoss>
struct TrainingData {
  const SequenceSet& train;
  const SequenceSet& validation = no_sequences();  ///< empty: no validation loss is computed
  L loss{};
  LoopOptions loop{};
};

/// What a callback sees: the model being trained, the result so far (history without the
/// current epoch) and whether validation losses are computed.
template <class Scalar>
struct TrainState {
  Model<Scalar>& model;
  TrainResult& result;
  bool has_validation = false;
};

/**
 * @brief A training callback (ensmallen style): a type with any of
 *   - `on_begin(TrainState<Scalar>&)` before the first epoch,
 *   - `on_epoch(EpochReport&, TrainState<Scalar>&)` after every epoch, returning `bool` (true:
 *     stop after this epoch) or void; it may set fields of the report (EarlyStopping sets
 *     `improved`), and later callbacks see them,
 *   - `on_end(TrainState<Scalar>&)` after the last epoch (may change the model and the result),
 * or a callable `f(const EpochReport&)` returning bool (stop) or void. The library never prints:
 * progress is a callback.
 */
template <class C, class Scalar>
concept TrainingCallback =
    requires(C& c, TrainState<Scalar>& s) { c.on_begin(s); } ||
    requires(C& c, EpochReport& r, TrainState<Scalar>& s) { c.on_epoch(r, s); } ||
    requires(C& c, TrainState<Scalar>& s) { c.on_end(s); } || std::invocable<C&, const EpochReport&>;

/// Early stopping on the validation loss with the best weights restored: an epoch improves when
/// its validation loss is below best − min_delta; after `patience` epochs without improvement the
/// run stops (0: never stops, still tracks the best). Inert without a validation set.
class EarlyStopping {
 public:
  explicit EarlyStopping(std::size_t patience = 10, double min_delta = 0.0, bool restore_best = true);

  template <class Scalar>
  void on_begin(TrainState<Scalar>& state);
  template <class Scalar>
  bool on_epoch(EpochReport& report, TrainState<Scalar>& state);
  template <class Scalar>
  void on_end(TrainState<Scalar>& state);

  [[nodiscard]] std::size_t best_epoch() const noexcept { return best_epoch_; }
  [[nodiscard]] double best_loss() const noexcept { return best_loss_; }

 private:
  std::size_t patience_;
  double min_delta_;
  bool restore_best_;
  std::size_t since_best_ = 0;
  std::size_t best_epoch_ = 0;
  bool stopped_ = false;
  double best_loss_ = std::numeric_limits<double>::infinity();
  Vector best_;  // best weights as doubles (float → double → float is exact)
};

/**
 * @brief Train `model` in place: per epoch optionally shuffle (Fisher–Yates with
 *        phm::Rng(loop.seed), one stream over all epochs), then per batch forward, data.loss,
 *        BPTT, clip_grad_norm_(loop.clip_norm), optimizer.step; then the validation loss (when
 *        data.validation is not empty) and the callbacks in argument order.
 *
 * Stops after loop.max_epochs, at a non-finite gradient norm or loss (that step is skipped), or
 * when a callback asks to (StopReason::callback; EarlyStopping reports early_stopping). Without
 * EarlyStopping the model keeps its final weights and best_epoch is the last epoch.
 * @throws phm::invalid_argument on an empty training set, a feature-count mismatch,
 *         batch_size < 1 or a non-finite clip_norm.
 */
template <class Scalar, class L, Optimizer<Scalar> O, TrainingCallback<Scalar>... C>
  requires LossFunction<L, Scalar> && LossFunction<L, double>
TrainResult train(Model<Scalar>& model, const TrainingData<L>& data, O& optimizer, C&&... callbacks);

}  // namespace phm::lstm

#include <phm/lstm/trainer_impl.hpp>

#endif  // PHM_LSTM_TRAINER_HPP
