// The module libphm_io_sound.so: the WAV/FLAC reader of src/io/sound.cpp (libsndfile) behind the
// backend entry table (docs/io.md, "Backends").
#include "module_entry.hpp"

#include <sndfile.h>

#include <string>

namespace {

using namespace phm::io;

Recording read_file(const std::filesystem::path& path, const ReadOptions&) { return detail::read_sound(path); }

Recording read_bytes(std::span<const std::byte> bytes, const std::string& where, const ReadOptions&) {
  return detail::read_sound_bytes(bytes, where);
}

}  // namespace

extern "C" const phm::io::detail::BackendEntry* phm_io_backend_entry() {
  static const std::string library = sf_version_string();  // "libsndfile-1.2.0"
  static const phm::io::detail::BackendEntry entry = phm::io::detail::module_entry(library.c_str(), read_file, read_bytes);
  return &entry;
}
