// libFuzzer target: the WAV / FLAC reader behind phm::io::read_recording (libsndfile, through a
// scratch file, fuzz_file.hpp). libsndfile detects the container from the bytes, so one target with
// WAV and FLAC seeds covers both.
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_file(data, size, ".wav", phm::io::Format::wav);
}
