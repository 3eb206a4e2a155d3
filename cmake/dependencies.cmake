# Every dependency comes from the system (Debian packages); nothing is downloaded.
list(PREPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED CONFIG)   # Boost.Odeint is header-only: Boost::headers
find_package(nlohmann_json 3.10 REQUIRED)
find_package(FFTW3 REQUIRED)               # cmake/FindFFTW3.cmake (FFTW's own config is broken on Debian)
find_package(Threads REQUIRED)
# fast_float (libfast-float-dev, header only, private): the number reader of the CSV readers' fast
# paths, ~15 % faster than libstdc++'s from_chars, which is the same algorithm (src/io/decimal.hpp).
find_package(FastFloat 3 REQUIRED)

# ---- Optional readers of recording formats (docs/io.md) -------------------------------
# Each one found compiles its reader and defines PHM_HAVE_<X>; a missing one leaves a reader
# that throws phm::runtime_error naming the Debian package to install.
find_package(PkgConfig QUIET)
set(phm_optional_io_libs "")
set(phm_optional_io_defs "")
set(phm_optional_io_modules "")
if(PkgConfig_FOUND)
  foreach(dep IN ITEMS "LIBZIP;libzip" "MATIO;matio" "HDF5;hdf5" "SNDFILE;sndfile" "SAMPLERATE;samplerate")
    list(GET dep 0 macro)
    list(GET dep 1 module)
    if(NOT DEFINED PHM_WITH_${macro} OR PHM_WITH_${macro})
      pkg_check_modules(phm_${macro} QUIET IMPORTED_TARGET GLOBAL ${module})
    endif()
    if(phm_${macro}_FOUND AND macro MATCHES "^(MATIO|HDF5|SNDFILE|LIBZIP)$")
      # Linked only by its backend module libphm_io_<name>.so, loaded on first use (docs/io.md, "Backends").
      message(STATUS "phm: ${module} found: its reader is built as a backend module")
    elseif(phm_${macro}_FOUND)
      list(APPEND phm_optional_io_libs PkgConfig::phm_${macro})
      list(APPEND phm_optional_io_defs PHM_HAVE_${macro})
      list(APPEND phm_optional_io_modules "${macro}:${module}")
      message(STATUS "phm: ${module} found: its reader is compiled in")
    else()
      message(STATUS "phm: ${module} not found: its reader reports the missing package at run time")
    endif()
  endforeach()
endif()

# zlib (zlib1g-dev, which libzip and libmatio need anyway): with libmatio, phm inflates the header
# of each compressed .mat variable itself and refuses sizes libmatio would allocate unchecked
# (docs/error_handling.md, "Limits"). Only src/io/mat.cpp uses it: the .mat module links it.
if(phm_MATIO_FOUND)
  pkg_check_modules(phm_ZLIB QUIET IMPORTED_TARGET GLOBAL zlib)
endif()

# ---- Optional MPI for `phm sweep` across ranks (docs/sweep.md) ---------------------------
# Found (Debian: libopenmpi-dev) -> the phm_mpi library and the MPI executor of the tool;
# not found (or -DPHM_WITH_MPI=OFF) -> sweeps run on threads only, as `phm --version` says.
set(PHM_HAVE_MPI OFF)
if(NOT DEFINED PHM_WITH_MPI OR PHM_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(PHM_HAVE_MPI ON)
    message(STATUS "phm: MPI ${MPI_CXX_VERSION} found: phm sweep runs across ranks (phm_mpi)")
  else()
    message(STATUS "phm: MPI not found: phm sweep runs on threads only")
  endif()
endif()

# ---- Python bindings `import phm` (docs/python.md) -------------------------------------
# pybind11-dev + python3-dev: found -> PHM_PYTHON defaults to ON and python/ builds phm._core;
# missing -> silently OFF. Never under the sanitizers: an ASan-instrumented extension cannot be
# loaded into a non-ASan interpreter without LD_PRELOAD of the ASan runtime.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's interpreter: its numpy/scikit-learn/torch are the peers
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(phm_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT PHM_SANITIZE AND NOT PHM_FUZZ)
  set(phm_python_default ON)
endif()
option(PHM_PYTHON "Build the Python package phm (pybind11; needs pybind11-dev and python3-dev)" ${phm_python_default})
