// The module libphm_io_npz.so: the .npz reader of src/io/npz.cpp (libzip) behind its entry table
// (src/io/backend.hpp, NpzEntry; docs/io.md, "Backends").
#include "../backend.hpp"

#include "backend_stamp.hpp"

#include <phm/core/version.hpp>

#include <zip.h>

#include <string>

extern "C" const phm::io::detail::NpzEntry* phm_io_npz_entry() {
  namespace d = phm::io::detail;
  static const std::string library = std::string("libzip ") + zip_libzip_version();
  static const d::NpzEntry entry{d::npz_abi,          sizeof(d::NpzEntry), phm::version_string(), PHM_BACKEND_BUILD_STAMP,
                                 d::npz_layout_signature(), library.c_str(), d::read_npz_file,     d::read_npz_bytes};
  return &entry;
}
