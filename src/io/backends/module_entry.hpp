// Internal to the backend modules (src/io/backends/*_module.cpp): the entry table every module
// exports, filled with this build's stamp (docs/io.md, "Backends").
#pragma once

#include "../backend.hpp"

#include "backend_stamp.hpp"

#include <phm/core/version.hpp>

#include <string>

namespace phm::io::detail {

/// The table of a module whose readers are `file` and `bytes` and whose library is `library`.
[[nodiscard]] inline BackendEntry module_entry(const char* library, decltype(BackendEntry::read_file) file,
                                               decltype(BackendEntry::read_bytes) bytes) noexcept {
  return BackendEntry{backend_abi, sizeof(BackendEntry), phm::version_string(), PHM_BACKEND_BUILD_STAMP,
                      layout_signature(), library, file, bytes};
}

/// The table a module's phm_io_backend_entry returns: built once, on the first call, with the
/// library's version as `library()` reports it at run time.
template <auto read_file, auto read_bytes, auto library>
[[nodiscard]] const BackendEntry* exported_entry() {
  static const std::string name = library();
  static const BackendEntry entry = module_entry(name.c_str(), read_file, read_bytes);
  return &entry;
}

}  // namespace phm::io::detail
