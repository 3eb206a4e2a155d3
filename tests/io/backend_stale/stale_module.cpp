// A module that is not this build's (tests/io/backend_test.cpp): with PHM_STALE_ABI, an entry
// table of another ABI; otherwise this ABI with another build stamp. Built as libphm_io_mat.so
// in a folder of its own, so the core finds it where it looks for the real one.
#include "../../../src/io/backend.hpp"

extern "C" const phm::io::detail::BackendEntry* phm_io_backend_entry() {
#ifdef PHM_STALE_ABI
  static const phm::io::detail::BackendEntry entry{999, 8, nullptr, nullptr, 0, nullptr, nullptr, nullptr};
#else
  static const phm::io::detail::BackendEntry entry{phm::io::detail::backend_abi,
                                                    sizeof(phm::io::detail::BackendEntry),
                                                    phm::version_string(),
                                                    "stale-build",
                                                    phm::io::detail::layout_signature(),
                                                    "none",
                                                    nullptr,
                                                    nullptr};
#endif
  return &entry;
}
