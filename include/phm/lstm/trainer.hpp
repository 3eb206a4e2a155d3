// phm::lstm::train — mini-batch Adam training with shuffling, gradient clipping and early
// stopping on a validation set (best weights restored), deterministic for a seed.
#ifndef PHM_LSTM_TRAINER_HPP
#define PHM_LSTM_TRAINER_HPP

#include <phm/core.hpp>
#include <phm/lstm/adam.hpp>
#include <phm/lstm/model.hpp>
#include <phm/lstm/sequence_set.hpp>

#include <cstddef>
#include <cstdint>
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
  std::size_t best_epoch = 0;      ///< epoch whose weights the model holds (0: initial weights / no validation)
  double best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  StopReason reason = StopReason::max_epochs;
};

/**
 * @brief Train `model` in place on `train` (validation optional: pass an empty set to disable
 *        early stopping), the PyTorch loop: per epoch optionally shuffle (Fisher–Yates with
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

}  // namespace phm::lstm

#endif  // PHM_LSTM_TRAINER_HPP
