// The module libphm_sweep_mpi.so: MpiExecutor (src/sweep/mpi/executor.cpp, linked from phm_mpi)
// behind the entry table of src/sweep/mpi_module.hpp (docs/sweep.md, "Building").
#include "../../mpi_module.hpp"

#include "backend_stamp.hpp"  // configured by CMake: the build stamp the core checks

#include <phm/core/version.hpp>
#include <phm/sweep/mpi.hpp>

#include <string>

namespace {

using phm::sweep::MpiExecutor;

void* create(unsigned rank0_threads) { return new MpiExecutor(nullptr, nullptr, rank0_threads); }
void destroy(void* executor) noexcept { delete static_cast<MpiExecutor*>(executor); }
void run(void* executor, const std::vector<std::size_t>& todo, const phm::sweep::PointTask& task,
         const phm::sweep::PointSink& sink) {
  static_cast<MpiExecutor*>(executor)->run(todo, task, sink);
}
int rank(const void* executor) noexcept { return static_cast<const MpiExecutor*>(executor)->rank(); }
int size(const void* executor) noexcept { return static_cast<const MpiExecutor*>(executor)->size(); }

}  // namespace

extern "C" const phm::sweep::detail::MpiEntry* phm_sweep_mpi_entry() {
  // MPI_Get_library_version may be called before MPI_Init (MPI-3.1, section 8.1.1).
  static const std::string library = MpiExecutor::library_version();
  static const phm::sweep::detail::MpiEntry entry{phm::sweep::detail::mpi_module_abi,
                                                  sizeof(phm::sweep::detail::MpiEntry),
                                                  phm::version_string(),
                                                  PHM_BACKEND_BUILD_STAMP,
                                                  phm::sweep::detail::mpi_layout_signature(),
                                                  library.c_str(),
                                                  create,
                                                  destroy,
                                                  run,
                                                  rank,
                                                  size};
  return &entry;
}
