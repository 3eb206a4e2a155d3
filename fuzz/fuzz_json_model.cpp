// libFuzzer target: the component model file reader (phm simulate --model, "phm.dynamics.model"):
// read, build the runtime model (connections and validation), and write it back.
#include "fuzz_common.hpp"

#include <phm/dynamics.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const auto file = phm::dynamics::rotational::model_from_json(doc, "fuzz.json");
    (void)file.build();
    (void)phm::dynamics::rotational::model_to_json(file);
  });
}
