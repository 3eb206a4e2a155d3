// libFuzzer target: the Gaussian-mixture model reader (phm gmm score --model), then one score.
#include "fuzz_common.hpp"

#include <phm/gmm.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const auto model = phm::gmm::GaussianMixture::from_json(doc);
    if (model.n_features() <= 64) (void)model.score_samples(phm::Matrix::Zero(2, model.n_features()));
  });
}
