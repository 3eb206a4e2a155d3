// The module libphm_io_mat.so: the .mat reader of src/io/mat.cpp (libmatio + zlib) behind the
// backend entry table (docs/io.md, "Backends").
#include "module_entry.hpp"

#include <matio.h>

#include <string>

namespace {

using namespace phm::io;

Recording file_reader(const std::filesystem::path& path, const ReadOptions& o) {
  return Recording{detail::read_mat(path, o), std::nullopt, ""};
}

Recording bytes_reader(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o) {
  return Recording{detail::read_mat_bytes(bytes, where, o), std::nullopt, ""};
}

std::string library_version() {
  int major = 0, minor = 0, release = 0;
  Mat_GetLibraryVersion(&major, &minor, &release);
  return "libmatio " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

}  // namespace

extern "C" const phm::io::detail::BackendEntry* phm_io_backend_entry() {
  return phm::io::detail::exported_entry<file_reader, bytes_reader, library_version>();
}
