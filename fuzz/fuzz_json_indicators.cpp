// libFuzzer target: the health-indicator readers (GMM-NLL and Mahalanobis indicator files).
#include "fuzz_common.hpp"

#include <phm/health.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const auto indicator = phm::health::indicator_from_json(doc);
    (void)indicator;
  });
}
