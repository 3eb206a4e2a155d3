// Shared body of the libFuzzer targets whose reader takes a path (libzip, libmatio, libsndfile and
// libhdf5 open files by name): the bytes are written to one scratch file per fuzzing process and
// read back through phm::io::read_recording, exactly as `phm ... --in file.<ext>` would.
#ifndef PHM_FUZZ_FILE_HPP
#define PHM_FUZZ_FILE_HPP

#include "fuzz_common.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace phm::fuzz {

/// The scratch file of this process, in /dev/shm when it exists (no disk traffic per input).
inline std::filesystem::path scratch_path(const char* extension) {
  static const std::filesystem::path folder = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  return folder / ("phm-fuzz-" + std::to_string(::getpid()) + extension);
}

/// Write the input, read it as a recording of `format`, touch every column. Only phm's exceptions
/// are expected; the scratch file is removed at exit.
inline int run_file(const std::uint8_t* data, std::size_t size, const char* extension, io::Format format) {
  static const std::filesystem::path path = scratch_path(extension);
  static const bool registered = [] {
    std::atexit([] { std::remove(path.c_str()); });
    return true;
  }();
  (void)registered;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) __builtin_trap();  // the scratch folder itself failed: not a finding of phm
  }
  try {
    io::ReadOptions options;
    options.format = format;
    const io::Recording recording = io::read_recording(path, options);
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

#endif  // PHM_FUZZ_FILE_HPP
