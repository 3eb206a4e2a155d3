// Full-training parity with PyTorch: a whole run of the reference scenario's loop (no shuffling,
// batches in file order, MSE, clip_grad_norm_ 1.0, Adam, validation loss per epoch, early
// stopping with best-weights restore) from the same initial weights, against
// tests/data/lstm/make_training_reference.py (torch, float64). The ctest reads the committed
// fixture; torch is needed only to regenerate it.
#include <phm/io.hpp>
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include "support/tolerance.hpp"
#include "torch_json.hpp"

using phm::Index;
using phm::Matrix;
using phm::test::IsClose;
namespace lstm = phm::lstm;

namespace {

using phm_test::json_matrix;

lstm::SequenceSet sequences(const nlohmann::json& inputs, const nlohmann::json& targets) {
  lstm::SequenceSet set(static_cast<Index>(inputs.front().front().size()));
  for (std::size_t n = 0; n < inputs.size(); ++n) set.add(json_matrix(inputs[n]), targets[n].get<double>(), 0);
  return set;
}

}  // namespace

TEST_CASE("train: a whole early-stopped run equals PyTorch's epoch by epoch (double)", "[lstm][reference]") {
  const auto doc = phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/lstm/torch_training_reference.json");
  auto model = lstm::model_from_json<double>(doc.at("initial"));
  const auto train = sequences(doc.at("train_inputs"), doc.at("train_targets"));
  const auto validation = sequences(doc.at("validation_inputs"), doc.at("validation_targets"));
  const auto& o = doc.at("options");
  lstm::TrainOptions opt;
  opt.batch_size = o.at("batch").get<Index>();
  opt.max_epochs = o.at("max_epochs").get<std::size_t>();
  opt.patience = o.at("patience").get<std::size_t>();
  opt.adam.learning_rate = o.at("lr").get<double>();
  opt.clip_norm = o.at("clip").get<double>();
  opt.shuffle = false;
  const auto r = lstm::train(model, train, validation, opt);

  const auto& history = doc.at("history");
  REQUIRE(r.history.size() == history.size());  // stopped at the same epoch
  CHECK(r.reason == lstm::StopReason::early_stopping);
  CHECK(r.best_epoch == doc.at("best_epoch").get<std::size_t>());
  // The same float64 computation in another summation order. Measured (the same run through
  // `phm lstm train --init --no-shuffle` on this fixture): losses and norms within 1.8e-15
  // relative, weights within 6.7e-16. Bounds 1e-12 relative, 1e-13 absolute on the weights:
  // room for other BLAS-free summation orders, far below any change of the algorithm.
  for (std::size_t e = 0; e < history.size(); ++e) {
    INFO("epoch " << e + 1);
    CHECK_THAT(r.history[e].train_loss, IsClose(history[e].at("train_loss").get<double>(), {.rel = 1e-12}));
    CHECK_THAT(r.history[e].validation_loss, IsClose(history[e].at("validation_loss").get<double>(), {.rel = 1e-12}));
    CHECK_THAT(r.history[e].gradient_norm, IsClose(history[e].at("gradient_norm").get<double>(), {.rel = 1e-12}));
  }
  // The restored best weights, entry by entry.
  for (const auto& p : model.parameter_info()) {
    const Matrix expected = json_matrix(doc.at("final").at(p.name));
    const Matrix got = model.parameter(p.name);
    REQUIRE(got.rows() == expected.rows());
    REQUIRE(got.cols() == expected.cols());
    for (Index i = 0; i < got.size(); ++i) {
      INFO(p.name << " entry " << i);
      CHECK_THAT(got.data()[i], IsClose(expected.data()[i], {.abs = 1e-13, .rel = 1e-12}));
    }
  }
}
