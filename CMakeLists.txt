cmake_minimum_required(VERSION 3.22)

# The version lives in one place: include/phm/core/version.hpp.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/phm/core/version.hpp" _phm_version_header)
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define PHM_VERSION_${part} ([0-9]+)" _ "${_phm_version_header}")
  set(_phm_version_${part} "${CMAKE_MATCH_1}")
endforeach()

project(phm
  VERSION "${_phm_version_MAJOR}.${_phm_version_MINOR}.${_phm_version_PATCH}"
  DESCRIPTION "Physics-aided prognostics and health management for servo-driven robot joints"
  LANGUAGES CXX)

include(cmake/prelude.cmake)
include(cmake/variables.cmake)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# ---- The library ------------------------------------------------------------------
# Header-mostly: templates live in include/phm; src/ holds the compiled part (file
# formats, FFTW plans, explicit instantiations). Every src/<module>/*.cpp belongs to it.
file(GLOB_RECURSE phm_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.cpp")
list(FILTER phm_sources EXCLUDE REGEX "/src/sweep/mpi/")  # phm_mpi below, only with MPI
# The readers on libmatio, libhdf5, libsndfile, libzip: backend modules, cmake/backends.cmake.
list(FILTER phm_sources EXCLUDE REGEX "/src/io/(mat|hdf5|sound|npz)\\.cpp$|/src/io/backends/")
add_library(phm_phm ${phm_sources})
add_library(phm::phm ALIAS phm_phm)
set_target_properties(phm_phm PROPERTIES
  OUTPUT_NAME phm
  EXPORT_NAME phm
  VERSION "${PROJECT_VERSION}"
  SOVERSION "${PROJECT_VERSION_MAJOR}"
  POSITION_INDEPENDENT_CODE ON)
target_compile_features(phm_phm PUBLIC cxx_std_20)
target_include_directories(phm_phm ${phm_warning_guard} PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(phm_phm
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE FFTW3::fftw3 FFTW3::fftw3f $<BUILD_INTERFACE:FastFloat::fast_float> ${phm_optional_io_libs})
target_compile_definitions(phm_phm PRIVATE ${phm_optional_io_defs})
phm_set_warnings(phm_phm)
include(cmake/backends.cmake)  # the format backend modules libphm_io_<name>.so (docs/io.md, "Backends")

# ---- phm_mpi: the MPI executor of phm::sweep (docs/sweep.md), built only when MPI is found,
# so that the core library never links MPI; the tool reaches it through the module below.
if(PHM_HAVE_MPI)
  file(GLOB phm_mpi_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/sweep/mpi/*.cpp")
  add_library(phm_mpi STATIC ${phm_mpi_sources})
  add_library(phm::phm_mpi ALIAS phm_mpi)
  set_target_properties(phm_mpi PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(phm_mpi PUBLIC phm::phm MPI::MPI_CXX)
  target_compile_definitions(phm_mpi PUBLIC PHM_HAVE_MPI)
  target_compile_definitions(phm_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only: no libmpi_cxx
  phm_set_warnings(phm_mpi)
  phm_add_mpi_module()  # libphm_sweep_mpi.so, what phm::phm opens for an MPI run (cmake/backends.cmake)
endif()

# ---- The command line tool --------------------------------------------------------
if(PHM_BUILD_TOOLS)
  add_subdirectory(examples/phm)
endif()

if(PHM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(PHM_INSTALL)
  include(cmake/install-rules.cmake)
endif()

if(PHM_DEVELOPER_MODE)
  include(cmake/dev-mode.cmake)
endif()

# ---- The Python package `phm` (docs/python.md) --------------------------------------
if(PHM_PYTHON)
  add_subdirectory(python)
endif()

# Every binary of this build that may read a .mat/HDF5/WAV file finds its modules built.
phm_finish_backends()
