// libFuzzer target: the LSTM weights reader (phm lstm predict --weights, PyTorch state_dict dumps).
#include "fuzz_common.hpp"

#include <phm/lstm.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const auto model = phm::lstm::model_from_json<double>(doc);
    (void)phm::lstm::to_json(model);
  });
}
