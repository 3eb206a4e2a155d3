// libFuzzer target: the mode table and simulation configuration readers (phm simulate --modes/--config).
#include "fuzz_common.hpp"

#include <phm/dynamics.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    if (doc.is_object() && doc.contains("drivetrain")) (void)phm::dynamics::config_from_json(doc);
    else (void)phm::dynamics::modes_from_json(doc, "fuzz.json");
  });
}
