// libFuzzer target: the .mat reader behind phm::io::read_recording (through a scratch file, fuzz_file.hpp).
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_file(data, size, ".mat", phm::io::Format::mat);
}
