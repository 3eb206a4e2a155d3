// Internal to the MPI executor's module (docs/sweep.md, "Building"): the entry table that
// libphm_sweep_mpi.so (src/sweep/mpi/module/mpi_module.cpp) exports and the core
// (src/sweep/mpi_module.cpp) calls. Found, opened and checked by the loader of the format
// backends (src/io/backend.hpp), with the same build stamp.
#pragma once

#include <phm/sweep/run.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace phm::sweep::detail {

/// Bumped whenever MpiEntry changes: a module of another ABI is refused before its fields are read.
inline constexpr std::uint32_t mpi_module_abi = 1;

/// The sizes of what crosses the boundary by reference (a changed PointRecord, std::function, ...).
[[nodiscard]] constexpr std::uint64_t mpi_layout_signature() noexcept {
  return (std::uint64_t{sizeof(PointRecord)} << 48) ^ (std::uint64_t{sizeof(PointTask)} << 32) ^
         (std::uint64_t{sizeof(PointSink)} << 16) ^ (std::uint64_t{sizeof(std::vector<std::size_t>)} << 8) ^
         std::uint64_t{sizeof(std::string)};
}

/// What the module exports. The first five fields are those of every module table (header_refusal).
struct MpiEntry {
  std::uint32_t abi;         ///< mpi_module_abi of the module's build
  std::uint32_t entry_size;  ///< sizeof(MpiEntry) of the module's build
  const char* phm_version;   ///< phm::version_string()
  const char* build_stamp;   ///< PHM_BACKEND_BUILD_STAMP
  std::uint64_t layout;      ///< mpi_layout_signature()
  const char* library;       ///< MPI_Get_library_version's first line, e.g. "Open MPI v4.1.4"
  /// A new MpiExecutor (MPI_Init_thread); throws phm::runtime_error.
  void* (*create)(unsigned rank0_threads);
  /// Deletes it (stops serving ranks, MPI_Finalize).
  void (*destroy)(void* executor) noexcept;
  void (*run)(void* executor, const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink);
  int (*rank)(const void* executor) noexcept;
  int (*size)(const void* executor) noexcept;
};

inline constexpr const char* mpi_module_file = "libphm_sweep_mpi.so";
inline constexpr const char* mpi_entry_symbol = "phm_sweep_mpi_entry";

}  // namespace phm::sweep::detail

/// Defined by the module; the only symbol it exports.
extern "C" __attribute__((visibility("default"))) const phm::sweep::detail::MpiEntry* phm_sweep_mpi_entry();
