// phm::sweep::MpiExecutor — points handed out over MPI ranks (docs/sweep.md, "Cluster use").
// Defined in the library phm::phm_mpi (CMake target phm_mpi), built only when CMake finds MPI;
// the core library never links MPI. Without linking MPI, phm::phm reaches the same executor
// through the module libphm_sweep_mpi.so: phm/sweep/mpi_module.hpp (what `phm sweep` uses).
#ifndef PHM_SWEEP_MPI_HPP
#define PHM_SWEEP_MPI_HPP

#include <phm/sweep/run.hpp>

#include <memory>
#include <string>

namespace phm::sweep {

/**
 * @brief Dynamic hand-out over MPI_COMM_WORLD. Rank 0 runs the dispatcher on its main thread
 *        (MPI_THREAD_FUNNELED) and also computes points on `rank0_threads` worker threads, so
 *        that on a machine with as many cores as ranks no core sits idle; every other rank asks
 *        for one point at a time, computes it and sends its record back with the next request.
 *        Rank 0 alone calls the sink (and so writes). Two messages per point (hand-out, record).
 *        Constructing it calls MPI_Init_thread; the destructor stops waiting ranks (also when
 *        rank 0 failed before or during run()) and calls MPI_Finalize.
 */
class MpiExecutor {
 public:
  MpiExecutor(int* argc, char*** argv, unsigned rank0_threads = 1);
  ~MpiExecutor();
  MpiExecutor(const MpiExecutor&) = delete;
  MpiExecutor& operator=(const MpiExecutor&) = delete;

  void run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink);
  [[nodiscard]] bool writes() const noexcept { return rank() == 0; }
  [[nodiscard]] int rank() const noexcept;
  [[nodiscard]] int size() const noexcept;

  /// Whether this process was started by an MPI launcher (mpirun/mpiexec, srun with PMI/PMIx):
  /// its environment variables, so a plain run never initialises MPI.
  [[nodiscard]] static bool launched_by_mpi() noexcept;
  /// The MPI library's version line (MPI_Get_library_version), e.g. "Open MPI v4.1.4, ...".
  [[nodiscard]] static std::string library_version();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace phm::sweep

#endif  // PHM_SWEEP_MPI_HPP
