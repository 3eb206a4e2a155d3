// The module libphm_io_sound.so: the WAV/FLAC reader of src/io/sound.cpp (libsndfile) behind the
// backend entry table (docs/io.md, "Backends").
#include "module_entry.hpp"

#include <sndfile.h>

#include <string>

namespace {

using namespace phm::io;

Recording file_reader(const std::filesystem::path& path, const ReadOptions&) { return detail::read_sound(path); }

Recording bytes_reader(std::span<const std::byte> bytes, const std::string& where, const ReadOptions&) {
  return detail::read_sound_bytes(bytes, where);
}

std::string library_version() { return sf_version_string(); }  // "libsndfile-1.2.0"

}  // namespace

extern "C" const phm::io::detail::BackendEntry* phm_io_backend_entry() {
  return phm::io::detail::exported_entry<file_reader, bytes_reader, library_version>();
}
