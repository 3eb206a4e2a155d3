// Definitions of the templates declared in phm/lstm/trainer.hpp (included from there): the
// generic training loop, the callback dispatch and EarlyStopping.
#ifndef PHM_LSTM_TRAINER_IMPL_HPP
#define PHM_LSTM_TRAINER_IMPL_HPP

#include <phm/lstm/trainer.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>

namespace phm::lstm {
namespace detail {

template <class Scalar, class C>
void callback_begin(C& c, TrainState<Scalar>& state) {
  if constexpr (requires { c.on_begin(state); }) c.on_begin(state);
}

/// Runs one callback after an epoch; true when it asks to stop.
template <class Scalar, class C>
bool callback_epoch(C& c, EpochReport& report, TrainState<Scalar>& state) {
  if constexpr (requires { c.on_epoch(report, state); }) {
    if constexpr (std::is_same_v<decltype(c.on_epoch(report, state)), void>) {
      c.on_epoch(report, state);
      return false;
    } else {
      return static_cast<bool>(c.on_epoch(report, state));
    }
  } else if constexpr (std::invocable<C&, const EpochReport&>) {
    const EpochReport& r = report;
    if constexpr (std::is_same_v<std::invoke_result_t<C&, const EpochReport&>, void>) {
      c(r);
      return false;
    } else {
      return static_cast<bool>(c(r));
    }
  } else {
    return false;
  }
}

template <class Scalar, class C>
void callback_end(C& c, TrainState<Scalar>& state) {
  if constexpr (requires { c.on_end(state); }) c.on_end(state);
}

/// Figures of one pass over the training set.
struct EpochPass {
  double loss_sum = 0.0;
  double norm_sum = 0.0;
  std::size_t batches = 0;
  bool finite = true;
};

/// One epoch of mini-batches in `order`: forward, loss, BPTT, clipping, optimizer step.
template <class Scalar, class L, class O>
EpochPass train_epoch(Model<Scalar>& model, const TrainingData<L>& data, O& optimizer, const std::vector<Index>& order,
                      Batch<Scalar>& batch, Workspace<Scalar>& ws, VectorX<Scalar>& gradient) {
  EpochPass pass;
  const auto step = static_cast<std::size_t>(data.loop.batch_size);
  for (std::size_t first = 0; first < order.size(); first += step) {
    const auto count = std::min(step, order.size() - first);
    make_batch(data.train, order, first, count, batch);
    const Scalar loss = model.loss_and_gradient(batch, ws, gradient, data.loss);
    const double norm = clip_grad_norm(gradient, model.parameter_info(), data.loop.clip_norm);
    if (!std::isfinite(norm) || !std::isfinite(static_cast<double>(loss))) {
      pass.finite = false;
      break;
    }
    optimizer.step(model.parameters(), gradient);
    pass.loss_sum += static_cast<double>(loss) * static_cast<double>(count);
    pass.norm_sum += norm;
    ++pass.batches;
  }
  return pass;
}

void check_training_data(const SequenceSet& train, const SequenceSet& validation, const LoopOptions& loop,
                         Index input_size);

}  // namespace detail

template <class Scalar, class L, Optimizer<Scalar> O, TrainingCallback<Scalar>... C>
  requires LossFunction<L, Scalar> && LossFunction<L, double>
TrainResult train(Model<Scalar>& model, const TrainingData<L>& data, O& optimizer, C&&... callbacks) {
  detail::check_training_data(data.train, data.validation, data.loop, model.config().input_size);
  Rng rng(data.loop.seed);
  std::vector<Index> order(static_cast<std::size_t>(data.train.size()));
  std::iota(order.begin(), order.end(), Index{0});
  Batch<Scalar> batch;
  Workspace<Scalar> ws;
  VectorX<Scalar> gradient;
  const auto step = static_cast<std::size_t>(data.loop.batch_size);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  TrainResult result;
  TrainState<Scalar> state{model, result, !data.validation.empty()};
  (detail::callback_begin(callbacks, state), ...);
  for (std::size_t epoch = 1; epoch <= data.loop.max_epochs; ++epoch) {
    if (data.loop.shuffle) shuffle(order.begin(), order.end(), rng);
    const detail::EpochPass pass = detail::train_epoch(model, data, optimizer, order, batch, ws, gradient);
    EpochReport report;
    report.epoch = epoch;
    report.train_loss =
        pass.batches > 0 ? pass.loss_sum / static_cast<double>(std::min(order.size(), pass.batches * step)) : nan;
    report.gradient_norm = pass.batches > 0 ? pass.norm_sum / static_cast<double>(pass.batches) : nan;
    if (pass.finite && state.has_validation)
      report.validation_loss = static_cast<double>(data.loss.value(model.predict(data.validation), data.validation.targets()));
    // Every callback sees every epoch (a stop request does not hide the epoch from the others).
    bool stop = false;
    ((stop = detail::callback_epoch(callbacks, report, state) || stop), ...);  // left to right
    result.history.push_back(report);
    if (!pass.finite) {
      result.reason = StopReason::non_finite_gradient;
      break;
    }
    if (stop) {
      result.reason = StopReason::callback;
      break;
    }
  }
  result.best_epoch = result.history.empty() ? 0 : result.history.back().epoch;
  (detail::callback_end(callbacks, state), ...);
  return result;
}

template <class Scalar>
void EarlyStopping::on_begin(TrainState<Scalar>& state) {
  since_best_ = 0;
  best_epoch_ = 0;
  stopped_ = false;
  best_loss_ = std::numeric_limits<double>::infinity();
  if (state.has_validation && restore_best_) best_ = state.model.parameters().template cast<double>();
}

template <class Scalar>
bool EarlyStopping::on_epoch(EpochReport& report, TrainState<Scalar>& state) {
  if (!state.has_validation) return false;
  if (report.validation_loss < best_loss_ - min_delta_) {
    best_loss_ = report.validation_loss;
    if (restore_best_) best_ = state.model.parameters().template cast<double>();
    best_epoch_ = report.epoch;
    report.improved = true;
    since_best_ = 0;
  } else {
    ++since_best_;
  }
  stopped_ = patience_ > 0 && since_best_ >= patience_;
  return stopped_;
}

template <class Scalar>
void EarlyStopping::on_end(TrainState<Scalar>& state) {
  if (!state.has_validation) return;
  state.result.best_validation_loss = best_loss_;
  if (restore_best_) {
    state.model.parameters() = best_.template cast<Scalar>();
    state.result.best_epoch = best_epoch_;
  }
  if (stopped_ && state.result.reason == StopReason::callback) state.result.reason = StopReason::early_stopping;
}

}  // namespace phm::lstm

#endif  // PHM_LSTM_TRAINER_IMPL_HPP
