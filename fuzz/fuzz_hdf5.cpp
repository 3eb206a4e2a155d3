// libFuzzer target: the .h5 reader behind phm::io::read_recording (in memory, fuzz_recording.hpp),
// and first the walk of every object reachable from the root that runs before libmatio opens a
// MATLAB v7.3 file (src/io/hdf5_walk.hpp, H5HeaderCheck::everything): the same bytes, pure parsing,
// so it is fuzzed here at this target's rate rather than through libmatio's (docs/fuzzing.md).
#include "fuzz_recording.hpp"

#include "hdf5_walk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string where = "fuzz-input";
    phm::io::detail::H5HeaderCheck walk(std::string_view(reinterpret_cast<const char*>(data), size), where);
    if (walk.usable()) walk.everything();
  } catch (const phm::invalid_argument&) {
  }
  return phm::fuzz::run_recording(data, size, phm::io::Format::hdf5);
}
