// Shared body of the libFuzzer targets of the binary readers (.npz, .mat, HDF5, WAV/FLAC): the
// bytes go through phm::io::read_recording(bytes, options), the in-memory entry point, which runs
// the same readers and checks as `phm ... --in file.<ext>` without a file per input (docs/io.md).
#ifndef PHM_FUZZ_RECORDING_HPP
#define PHM_FUZZ_RECORDING_HPP

#include "fuzz_common.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <span>
#include <string>
#include <unistd.h>

namespace phm::fuzz {

/// PHM_FUZZ_VIA_FILE=1: the bytes go through a scratch file in /dev/shm and the path reader
/// instead (how the targets ran before the in-memory readers; kept to compare the rates).
inline io::Recording read_via_file(const std::uint8_t* data, std::size_t size, const io::ReadOptions& options) {
  static const std::string path = "/dev/shm/phm-fuzz-" + std::to_string(::getpid());
  static const bool registered = [] { return std::atexit([] { std::remove(path.c_str()); }) == 0; }();
  (void)registered;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) __builtin_trap();  // the scratch folder itself failed: not a finding of phm
  }
  return io::read_recording(path, options);
}

/// Read the input as a recording of `format`, touch every column. Only phm's exceptions are
/// expected.
inline int run_recording(const std::uint8_t* data, std::size_t size, io::Format format) {
  static const bool via_file = std::getenv("PHM_FUZZ_VIA_FILE") != nullptr;
  try {
    io::ReadOptions options;
    options.format = format;
    const io::Recording recording = via_file ? read_via_file(data, size, options)
                                             : io::read_recording(std::as_bytes(std::span(data, size)), options,
                                                                  "fuzz-input");
    const io::Table& table = recording.table;
    for (const auto& name : table.names())
      if (table.is_numeric(table.index(name)) && table.column(name).size() != static_cast<Index>(table.rows()))
        __builtin_trap();
  } catch (const phm::invalid_argument&) {
  } catch (const phm::runtime_error&) {
  }
  return 0;
}

}  // namespace phm::fuzz

#endif  // PHM_FUZZ_RECORDING_HPP
