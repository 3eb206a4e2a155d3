// libFuzzer target: the pipeline configuration reader (phm reproduce --config).
#include "fuzz_common.hpp"

#include <phm/pipeline.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const auto config = phm::pipeline::config_from_json(doc);
    (void)phm::pipeline::config_to_json(config);
  });
}
