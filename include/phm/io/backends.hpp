// phm::io format backends: the readers of .mat (libmatio), HDF5 (libhdf5) and WAV/FLAC
// (libsndfile) live in modules libphm_io_<name>.so that phm loads the first time such a file is
// read, so a program reading only CSV or .npy never maps those libraries (docs/io.md, "Backends").
#ifndef PHM_IO_BACKENDS_HPP
#define PHM_IO_BACKENDS_HPP

#include <filesystem>
#include <string>
#include <vector>

namespace phm::io {

/// Whether a backend module loads, and from where (`phm --version` prints these).
struct BackendStatus {
  std::string formats;           ///< ".mat", ".h5/.hdf5", ".wav/.flac"
  std::string module;            ///< libphm_io_mat.so, ...
  bool loaded = false;
  std::string library;           ///< loaded: the third-party library and its version ("libmatio 1.5.23")
  std::filesystem::path file;    ///< loaded: the module file
  std::string failure;           ///< not loaded: why, naming every folder searched
};

/// Loads every backend module (once per process, as a first read would) and reports each.
/// Never throws for a missing module: that is a status.
[[nodiscard]] std::vector<BackendStatus> backend_status();

}  // namespace phm::io

#endif
