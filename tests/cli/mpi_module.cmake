cmake_minimum_required(VERSION 3.22)  # script mode: modern policies (quoted arguments are not variables)
# The MPI executor's module from the command line (docs/sweep.md, "Building"): a sweep on threads
# maps no MPI library (the dynamic loader's own log, LD_DEBUG=files), `--mpi on` opens
# libphm_sweep_mpi.so and libmpi and gives the threads' results; a copied tree <prefix>/bin/phm +
# <prefix>/lib/phm/ finds the module beside it; no module anywhere is one `phm: error:` line
# naming PHM_BACKEND_PATH, with no output folder, and `phm --version` says it.
# Inputs: PHM, WORK, DATA, MODULES (the build tree's module folder).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
set(tiny "${DATA}/sweep/tiny.json")
# (LeakSanitizer would report Open MPI's own allocations in the sanitizer build.)
set(ENV{ASAN_OPTIONS} "detect_leaks=0:abort_on_error=1:strict_string_checks=1")

# The objects the dynamic loader opened, from its log on stderr (one "file=<name> [0]; ..." per object).
function(loaded_objects name)
  string(REGEX MATCHALL "file=[^ ]+" files "${err}")
  list(REMOVE_DUPLICATES files)
  list(JOIN files " " files)
  set(${name} "${files}" PARENT_SCOPE)
endfunction()

set(ENV{LD_DEBUG} "files")
phm_ok(threads sweep --config "${tiny}" --out t --threads 1 --quiet)
loaded_objects(objects)
if(NOT objects MATCHES "libfftw3")  # the log is there: phm's own libraries are in it
  message(FATAL_ERROR "threads: no dynamic loader log on stderr: ${err}")
endif()
if(objects MATCHES "libmpi|libopen-pal|libopen-rte|libphm_sweep_mpi")
  message(FATAL_ERROR "a sweep on threads mapped MPI: ${objects}")
endif()

# A copy of the tool with the module beside it, as an install tree moved elsewhere.
set(tree "${dir}/moved")
file(MAKE_DIRECTORY "${tree}/bin" "${tree}/lib/phm" "${dir}/empty")
file(COPY "${PHM}" DESTINATION "${tree}/bin")
file(COPY "${MODULES}/libphm_sweep_mpi.so" DESTINATION "${tree}/lib/phm")
get_filename_component(name "${PHM}" NAME)
set(PHM "${tree}/bin/${name}")
phm_ok(mpi_on sweep --config "${tiny}" --out m --mpi on --quiet)
loaded_objects(objects)
if(NOT objects MATCHES "file=${tree}/lib/phm/libphm_sweep_mpi\\.so" OR NOT objects MATCHES "file=libmpi\\.so")
  message(FATAL_ERROR "--mpi on did not open the moved tree's module and libmpi: ${objects}")
endif()
unset(ENV{LD_DEBUG})
file(READ "${dir}/t/results.csv" threads)
file(READ "${dir}/m/results.csv" ranks)
if(NOT threads STREQUAL ranks)
  message(FATAL_ERROR "--mpi on (one rank) and --threads 1 give different results.csv")
endif()
phm_ok(version_moved --version)
if(NOT out MATCHES "\nMPI: libphm_sweep_mpi\\.so \\([^)]+\\) from ${tree}/lib/phm: phm sweep runs across mpirun ranks")
  message(FATAL_ERROR "--version of the moved tree: ${out}")
endif()

# No module anywhere: the folder list is an empty folder only.
set(ENV{PHM_BACKEND_PATH} "${dir}/empty")
set(ENV{PHM_BACKEND_PATH_ONLY} "1")
phm_run(sweep --config "${tiny}" --out none --mpi on --quiet)
phm_check_error("missing module" "^phm: error: --mpi on: running on MPI ranks: the backend module libphm_sweep_mpi\\.so \
was not found or refused; searched: ${dir}/empty \\(no libphm_sweep_mpi\\.so\\) \\(set PHM_BACKEND_PATH to the folder")
if(EXISTS "${dir}/none")
  message(FATAL_ERROR "missing module: the --out folder was created")
endif()
set(ENV{PMI_RANK} "0")  # as srun would start it: --mpi auto asks for MPI too
phm_run(sweep --config "${tiny}" --out none --quiet)
phm_check_error("missing module under a launcher" "^phm: error: --mpi auto \\(started by an MPI launcher\\): running on MPI ranks: \
the backend module libphm_sweep_mpi\\.so was not found")
unset(ENV{PMI_RANK})
phm_ok(threads_without_module sweep --config "${tiny}" --out t2 --threads 1 --quiet)
phm_ok(version_without_module --version)
if(NOT out MATCHES "\nMPI: not available, phm sweep runs on threads only: the backend module libphm_sweep_mpi\\.so was not found")
  message(FATAL_ERROR "--version without the module: ${out}")
endif()
