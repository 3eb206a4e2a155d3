// phm::sweep::MpiModuleExecutor — the MPI executor loaded on first use (docs/sweep.md, "Building").
// The executor of phm/sweep/mpi.hpp, built into the module libphm_sweep_mpi.so that alone links
// MPI; the core library opens it only when an MPI run is asked for, so a program that runs on
// threads never maps libmpi, Open RTE, hwloc, libevent, ... The module is found like the format
// backends (docs/io.md, "Backends": PHM_BACKEND_PATH, then beside the binary, the install folder
// and the build tree) and accepted only from the same build.
#ifndef PHM_SWEEP_MPI_MODULE_HPP
#define PHM_SWEEP_MPI_MODULE_HPP

#include <phm/sweep/run.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace phm::sweep {

/// Whether this process was started by an MPI launcher (mpirun/mpiexec, srun with PMI/PMIx): its
/// environment (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK, PMI_SIZE), so a plain run never opens MPI.
[[nodiscard]] bool launched_by_mpi() noexcept;

/**
 * @brief The dynamic hand-out of MpiExecutor (phm/sweep/mpi.hpp: rank 0 dispatches and computes on
 *        `rank0_threads` worker threads, every other rank computes one point at a time), called
 *        through libphm_sweep_mpi.so. Satisfies Executor. Constructing it loads the module (once
 *        per process) and calls MPI_Init_thread; the destructor stops waiting ranks and calls
 *        MPI_Finalize. One run per executor, one executor per process (MPI can be initialised once).
 */
class MpiModuleExecutor {
 public:
  /// @throws phm::runtime_error "<where>: running on MPI ranks: ..." when this phm was built without
  ///         MPI or no usable module is found (naming every folder searched and PHM_BACKEND_PATH),
  ///         or when MPI_Init_thread fails.
  explicit MpiModuleExecutor(unsigned rank0_threads = 1, const std::string& where = "phm::sweep::MpiModuleExecutor");
  ~MpiModuleExecutor();
  MpiModuleExecutor(const MpiModuleExecutor&) = delete;
  MpiModuleExecutor& operator=(const MpiModuleExecutor&) = delete;

  void run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink);
  [[nodiscard]] bool writes() const noexcept { return rank() == 0; }
  [[nodiscard]] int rank() const noexcept;
  [[nodiscard]] int size() const noexcept;

 private:
  const void* entry_;  ///< the module's entry table (src/sweep/mpi_module.hpp)
  void* executor_;     ///< the MpiExecutor the module made
};

/// Whether the MPI module loads, and from where (`phm --version` prints it).
struct MpiModuleStatus {
  std::string module;          ///< libphm_sweep_mpi.so
  bool loaded = false;
  std::string library;         ///< loaded: the MPI library's version line, e.g. "Open MPI v4.1.4"
  std::filesystem::path file;  ///< loaded: the module file
  std::string failure;         ///< not loaded: why, naming every folder searched
};

/// Loads the module (once per process, as the first MpiModuleExecutor would; MPI is not
/// initialised) and reports it. Never throws for a missing module: that is a status.
[[nodiscard]] MpiModuleStatus mpi_module_status();

}  // namespace phm::sweep

#endif  // PHM_SWEEP_MPI_MODULE_HPP
