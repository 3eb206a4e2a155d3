// libFuzzer target: the .npz reader behind phm::io::read_recording (in memory, fuzz_recording.hpp).
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_recording(data, size, phm::io::Format::npz);
}
