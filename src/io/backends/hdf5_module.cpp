// The module libphm_io_hdf5.so: the HDF5 reader of src/io/hdf5.cpp (libhdf5) behind the backend
// entry table (docs/io.md, "Backends").
#include "module_entry.hpp"

#include <hdf5.h>

#include <string>

namespace {

using namespace phm::io;

Recording file_reader(const std::filesystem::path& path, const ReadOptions& o) { return detail::read_hdf5(path, o); }

Recording bytes_reader(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o) {
  return detail::read_hdf5_image(bytes, where, o);
}

std::string library_version() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return "libhdf5 " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

}  // namespace

extern "C" const phm::io::detail::BackendEntry* phm_io_backend_entry() {
  return phm::io::detail::exported_entry<file_reader, bytes_reader, library_version>();
}
