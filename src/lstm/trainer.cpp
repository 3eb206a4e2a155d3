// phm::lstm::train (float and double): the reference-scenario trainer as a thin wrapper around
// the generic train(model, data, optimizer, callbacks...), and the non-template helpers.
#include <phm/lstm/trainer.hpp>

namespace phm::lstm {

const SequenceSet& no_sequences() {
  static const SequenceSet empty;
  return empty;
}

namespace detail {

void check_training_data(const SequenceSet& train, const SequenceSet& validation, const LoopOptions& loop,
                         Index input_size) {
  constexpr const char* where = "phm::lstm::train";
  PHM_CHECK(!train.empty(), where, "the training set is empty");
  PHM_CHECK(loop.batch_size >= 1, where, "options.batch_size must be >= 1, got ", loop.batch_size);
  PHM_CHECK(train.feature_count() == input_size, where, "training sequences have ", train.feature_count(),
            " features but the model expects ", input_size);
  PHM_CHECK(validation.empty() || validation.feature_count() == input_size, where, "validation sequences have ",
            validation.feature_count(), " features but the model expects ", input_size);
  check_finite(loop.clip_norm, where, "options.clip_norm");
}

}  // namespace detail

EarlyStopping::EarlyStopping(std::size_t patience, double min_delta, bool restore_best)
    : patience_(patience), min_delta_(min_delta), restore_best_(restore_best) {
  check_finite(min_delta, "phm::lstm::train", "options.min_delta");
}

namespace {

template <class Scalar, class L>
TrainResult train_reference(Model<Scalar>& model, const SequenceSet& train_set, const SequenceSet& validation,
                            const TrainOptions& options, L loss) {
  const TrainingData<L> data{.train = train_set,
                             .validation = validation,
                             .loss = loss,
                             .loop = {.max_epochs = options.max_epochs,
                                      .batch_size = options.batch_size,
                                      .clip_norm = options.clip_norm,
                                      .shuffle = options.shuffle,
                                      .seed = options.seed}};
  // Validate everything before the optimizer (the order of the error messages of version 0.1).
  detail::check_training_data(data.train, data.validation, data.loop, model.config().input_size);
  EarlyStopping early(options.patience, options.min_delta, options.restore_best);
  Adam<Scalar> adam(options.adam);
  const auto progress = [&options](const EpochReport& report) {
    if (options.on_epoch) options.on_epoch(report);
  };
  return train(model, data, adam, early, progress);
}

}  // namespace

template <class Scalar>
TrainResult train(Model<Scalar>& model, const SequenceSet& train_set, const SequenceSet& validation,
                  const TrainOptions& options) {
  switch (options.loss) {
    case Loss::mae: return train_reference(model, train_set, validation, options, MaeLoss{});
    case Loss::huber: return train_reference(model, train_set, validation, options, HuberLoss{});
    case Loss::mse:
    default: return train_reference(model, train_set, validation, options, MseLoss{});
  }
}

template TrainResult train<double>(Model<double>&, const SequenceSet&, const SequenceSet&, const TrainOptions&);
template TrainResult train<float>(Model<float>&, const SequenceSet&, const SequenceSet&, const TrainOptions&);

}  // namespace phm::lstm
