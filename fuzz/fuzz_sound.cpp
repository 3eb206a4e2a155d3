// libFuzzer target: the WAV / FLAC reader behind phm::io::read_recording (libsndfile, in memory,
// fuzz_recording.hpp). libsndfile detects the container from the bytes, so one target with
// WAV and FLAC seeds covers both.
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_recording(data, size, phm::io::Format::wav);
}
