// phm::lstm::train (float and double).
#include <phm/lstm/trainer.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace phm::lstm {

template <class Scalar>
TrainResult train(Model<Scalar>& model, const SequenceSet& train_set, const SequenceSet& validation,
                  const TrainOptions& options) {
  constexpr const char* where = "phm::lstm::train";
  PHM_CHECK(!train_set.empty(), where, "the training set is empty");
  PHM_CHECK(options.batch_size >= 1, where, "options.batch_size must be >= 1, got ", options.batch_size);
  PHM_CHECK(train_set.feature_count() == model.config().input_size, where, "training sequences have ",
            train_set.feature_count(), " features but the model expects ", model.config().input_size);
  PHM_CHECK(validation.empty() || validation.feature_count() == model.config().input_size, where,
            "validation sequences have ", validation.feature_count(), " features but the model expects ",
            model.config().input_size);
  check_finite(options.clip_norm, where, "options.clip_norm");
  check_finite(options.min_delta, where, "options.min_delta");

  Adam<Scalar> adam(options.adam);
  Rng rng(options.seed);
  std::vector<Index> order(static_cast<std::size_t>(train_set.size()));
  std::iota(order.begin(), order.end(), Index{0});

  Batch<Scalar> batch;
  Workspace<Scalar> ws;
  VectorX<Scalar> gradient;
  VectorX<Scalar> best = model.parameters();
  const bool validate = !validation.empty();
  const auto step = static_cast<std::size_t>(options.batch_size);

  TrainResult result;
  std::size_t since_best = 0;
  double best_loss = std::numeric_limits<double>::infinity();
  for (std::size_t epoch = 1; epoch <= options.max_epochs; ++epoch) {
    if (options.shuffle) shuffle(order.begin(), order.end(), rng);
    EpochReport report;
    report.epoch = epoch;
    double loss_sum = 0.0, norm_sum = 0.0;
    std::size_t batches = 0;
    bool finite = true;
    for (std::size_t first = 0; first < order.size(); first += step) {
      const auto count = std::min(step, order.size() - first);
      make_batch(train_set, order, first, count, batch);
      const Scalar loss = model.loss_and_gradient(batch, ws, gradient, options.loss);
      const double norm = clip_grad_norm(gradient, model.parameter_info(), options.clip_norm);
      if (!std::isfinite(norm) || !std::isfinite(static_cast<double>(loss))) {
        finite = false;
        break;
      }
      adam.step(model.parameters(), gradient);
      loss_sum += static_cast<double>(loss) * static_cast<double>(count);
      norm_sum += norm;
      ++batches;
    }
    report.train_loss = batches > 0 ? loss_sum / static_cast<double>(std::min(order.size(), batches * step))
                                   : std::numeric_limits<double>::quiet_NaN();
    report.gradient_norm = batches > 0 ? norm_sum / static_cast<double>(batches) : std::numeric_limits<double>::quiet_NaN();
    if (!finite) {
      result.history.push_back(report);
      if (options.on_epoch) options.on_epoch(report);
      result.reason = StopReason::non_finite_gradient;
      break;
    }
    if (validate) {
      report.validation_loss = model.evaluate(validation, options.loss);
      if (report.validation_loss < best_loss - options.min_delta) {
        best_loss = report.validation_loss;
        best = model.parameters();
        result.best_epoch = epoch;
        report.improved = true;
        since_best = 0;
      } else {
        ++since_best;
      }
    }
    result.history.push_back(report);
    if (options.on_epoch) options.on_epoch(report);
    if (validate && options.patience > 0 && since_best >= options.patience) {
      result.reason = StopReason::early_stopping;
      break;
    }
  }
  if (validate) {
    result.best_validation_loss = best_loss;
    if (options.restore_best) model.parameters() = best;
  } else {
    result.best_epoch = result.history.empty() ? 0 : result.history.back().epoch;
  }
  if (validate && !options.restore_best) result.best_epoch = result.history.empty() ? 0 : result.history.back().epoch;
  return result;
}

template TrainResult train<double>(Model<double>&, const SequenceSet&, const SequenceSet&, const TrainOptions&);
template TrainResult train<float>(Model<float>&, const SequenceSet&, const SequenceSet&, const TrainOptions&);

}  // namespace phm::lstm
