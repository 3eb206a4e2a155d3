// The MPI executor loaded on first use (phm/sweep/mpi_module.hpp): libphm_sweep_mpi.so found and
// checked by the format backends' loader (src/io/backend.hpp), opened with RTLD_GLOBAL.
#include "mpi_module.hpp"

#include "../io/backend.hpp"
#include "backend_stamp.hpp"  // configured by CMake: PHM_BACKEND_BUILT_MPI

#include <phm/sweep/mpi_module.hpp>

#include <cstdlib>
#include <mutex>

namespace phm::sweep {

namespace {

using detail::MpiEntry;

bool complete(const MpiEntry& e) noexcept {
  return e.library != nullptr && e.create != nullptr && e.destroy != nullptr && e.run != nullptr && e.rank != nullptr &&
         e.size != nullptr;
}

// The module, searched once per process, opened RTLD_GLOBAL: Open MPI opens its components (mca_*.so)
// with dlopen during MPI_Init, and some of them resolve libmpi's symbols from the global scope only
// (Debian 12's mca_pml_ob1.so has no NEEDED entry for libmpi at all). Open MPI 4.1 moves its own
// libraries into the global scope when it finds them local (a run opened RTLD_LOCAL works here), but
// that is not promised by MPI, older Open MPI nor MPICH: the usual rule, which mpi4py follows too, is
// that the program makes libmpi global. The module adds only its entry function to that scope (its
// copies of libphm and phm_mpi are hidden by --exclude-libs, cmake/backends.cmake).
const io::detail::ModuleLoad& mpi_load() {
  static std::once_flag once;
  static io::detail::ModuleLoad load;
  std::call_once(once, [] {
    if (PHM_BACKEND_BUILT_MPI == 0) {
      load.failure = "this phm was built without MPI (install libopenmpi-dev and rebuild)";
      return;
    }
    const io::detail::ModuleSpec spec{detail::mpi_module_file, detail::mpi_entry_symbol, true,
                                        io::detail::accept_table<MpiEntry, detail::mpi_module_abi,
                                                                 detail::mpi_layout_signature, complete>};
    load = io::detail::load_module_from(spec, io::detail::backend_search_path());
  });
  return load;
}

const MpiEntry& entry_of(const void* table) { return *static_cast<const MpiEntry*>(table); }

}  // namespace

bool launched_by_mpi() noexcept {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

MpiModuleExecutor::MpiModuleExecutor(unsigned rank0_threads, const std::string& where)
    : entry_(mpi_load().table), executor_(nullptr) {
  if (entry_ == nullptr) phm::detail::raise<runtime_error>(where, ": running on MPI ranks: ", mpi_load().failure);
  executor_ = entry_of(entry_).create(rank0_threads);
}

MpiModuleExecutor::~MpiModuleExecutor() { entry_of(entry_).destroy(executor_); }

void MpiModuleExecutor::run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink) {
  entry_of(entry_).run(executor_, todo, task, sink);
}

int MpiModuleExecutor::rank() const noexcept { return entry_of(entry_).rank(executor_); }
int MpiModuleExecutor::size() const noexcept { return entry_of(entry_).size(executor_); }

MpiModuleStatus mpi_module_status() {
  const io::detail::ModuleLoad& load = mpi_load();
  MpiModuleStatus s;
  s.module = detail::mpi_module_file;
  if (load.table != nullptr) {
    s.loaded = true;
    s.library = entry_of(load.table).library;
    s.file = load.file;
  } else {
    s.failure = load.failure;
  }
  return s;
}

}  // namespace phm::sweep
