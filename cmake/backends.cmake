# The format backend modules (docs/io.md, "Backends"): the readers on libmatio (+ zlib), libhdf5,
# libsndfile and libzip (.npz) are MODULE libraries libphm_io_<name>.so that alone link their library; the core
# (src/io/backend.cpp) dlopens one the first time its format is read. Each links the parts of the
# static, position-independent libphm it needs and keeps them to itself (--exclude-libs): only
# phm_io_backend_entry is exported. They are built with the flags of the library (the sanitizers
# of the asan preset come through CMAKE_CXX_FLAGS / add_compile_options like everywhere else).
set(phm_backend_module_dir "${PROJECT_BINARY_DIR}/lib/phm")
set(phm_backend_targets "")
set(phm_backend_built_MAT 0)
set(phm_backend_built_HDF5 0)
set(phm_backend_built_SOUND 0)
set(phm_backend_built_MPI 0)
set(phm_backend_built_NPZ 0)

function(phm_add_backend name macro)  # further arguments: the imported targets it links
  add_library(phm_io_${name} MODULE "${PROJECT_SOURCE_DIR}/src/io/${name}.cpp"
                                    "${PROJECT_SOURCE_DIR}/src/io/backends/${name}_module.cpp")
  set_target_properties(phm_io_${name} PROPERTIES
    OUTPUT_NAME phm_io_${name}
    PREFIX "lib"
    EXPORT_NAME io_${name}
    LIBRARY_OUTPUT_DIRECTORY "${phm_backend_module_dir}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(phm_io_${name} PRIVATE "${PROJECT_BINARY_DIR}/generated")
  target_compile_definitions(phm_io_${name} PRIVATE ${macro})
  target_link_libraries(phm_io_${name} PRIVATE phm_phm ${ARGN})
  # libphm.a's copies stay local to the module: no interposition with the core's own copies.
  target_link_options(phm_io_${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
  phm_set_warnings(phm_io_${name})
  set(phm_backend_targets ${phm_backend_targets} phm_io_${name} PARENT_SCOPE)
endfunction()

if(phm_MATIO_FOUND)
  set(phm_mat_defs PHM_HAVE_MATIO)
  set(phm_mat_libs PkgConfig::phm_MATIO)
  if(phm_ZLIB_FOUND)
    list(APPEND phm_mat_defs PHM_HAVE_ZLIB)
    list(APPEND phm_mat_libs PkgConfig::phm_ZLIB)
  endif()
  phm_add_backend(mat "${phm_mat_defs}" ${phm_mat_libs})
  set(phm_backend_built_MAT 1)
endif()
if(phm_HDF5_FOUND)
  phm_add_backend(hdf5 PHM_HAVE_HDF5 PkgConfig::phm_HDF5)
  set(phm_backend_built_HDF5 1)
endif()
if(phm_LIBZIP_FOUND)
  phm_add_backend(npz PHM_HAVE_LIBZIP PkgConfig::phm_LIBZIP)
  set(phm_backend_built_NPZ 1)
endif()
if(phm_SNDFILE_FOUND)
  phm_add_backend(sound PHM_HAVE_SNDFILE PkgConfig::phm_SNDFILE)
  set(phm_backend_built_SOUND 1)
endif()
# The MPI executor as a module, libphm_sweep_mpi.so (docs/sweep.md, "Building"): phm_mpi (the executor,
# linking MPI) behind the entry table of src/sweep/mpi_module.hpp; the core opens it only for an MPI
# run. Called from the MPI part of the top-level CMakeLists.txt once phm_mpi exists.
macro(phm_add_mpi_module)
  add_library(phm_sweep_mpi MODULE "${PROJECT_SOURCE_DIR}/src/sweep/mpi/module/mpi_module.cpp")
  set_target_properties(phm_sweep_mpi PROPERTIES
    OUTPUT_NAME phm_sweep_mpi
    PREFIX "lib"
    EXPORT_NAME sweep_mpi
    LIBRARY_OUTPUT_DIRECTORY "${phm_backend_module_dir}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(phm_sweep_mpi PRIVATE "${PROJECT_BINARY_DIR}/generated")
  target_link_libraries(phm_sweep_mpi PRIVATE phm_mpi)
  # As the format backends: libphm.a's and phm_mpi's copies stay local; only the entry is exported
  # (it is opened RTLD_GLOBAL, so nothing else of it may enter the global scope). --as-needed drops
  # libmpi_cxx, which MPI::MPI_CXX brings and the executor (MPI's C API only) does not use.
  target_link_options(phm_sweep_mpi PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
  phm_set_warnings(phm_sweep_mpi)
  list(APPEND phm_backend_targets phm_sweep_mpi)
  add_dependencies(phm_backends phm_sweep_mpi)
  set(phm_backend_built_MPI 1)
endmacro()

add_custom_target(phm_backends)
if(phm_backend_targets)
  add_dependencies(phm_backends ${phm_backend_targets})
endif()
target_include_directories(phm_phm PRIVATE "${PROJECT_BINARY_DIR}/generated")

# Called at the end of the top-level CMakeLists.txt, once every target and install folder is known:
# writes generated/backend_stamp.hpp and makes every executable and loadable library of this build
# depend on the modules, so that building a test, a fuzz target or the Python extension builds them.
function(phm_finish_backends)
  # The build stamp: a module is accepted only from the build that built the core.
  string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
  string(SHA1 stamp "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} \
${CMAKE_CXX_FLAGS_${config}} ${PHM_SANITIZE} ${PHM_FUZZ} ${PROJECT_BINARY_DIR}")
  string(SUBSTRING "${stamp}" 0 16 stamp)
  set(relative "")
  set(install_dir "${CMAKE_INSTALL_FULL_LIBDIR}/phm")
  set(origins "${CMAKE_INSTALL_FULL_BINDIR}")  # the tool; then the Python extension, if any
  if(DEFINED PHM_PYTHON_INSTALL_DIR)
    list(APPEND origins "${CMAKE_INSTALL_PREFIX}/${PHM_PYTHON_INSTALL_DIR}/phm")
  endif()
  foreach(origin IN LISTS origins)
    file(RELATIVE_PATH rel "${origin}" "${install_dir}")
    list(APPEND relative "\"${rel}\"")
  endforeach()
  list(APPEND relative "\"../lib/phm\"")  # build tree: bin/, tests/, fuzz/, bench/ beside lib/phm
  list(REMOVE_DUPLICATES relative)
  list(JOIN relative ", " relative)
  file(CONFIGURE OUTPUT "${PROJECT_BINARY_DIR}/generated/backend_stamp.hpp" CONTENT
"// Generated by cmake/backends.cmake: the build stamp and the folders of the backend modules.
#pragma once
#define PHM_BACKEND_BUILD_STAMP \"${stamp}\"
#define PHM_BACKEND_INSTALL_DIR \"${install_dir}\"
#define PHM_BACKEND_BUILD_DIR \"${phm_backend_module_dir}\"
#define PHM_BACKEND_RELATIVE_DIRS {${relative}}
#define PHM_BACKEND_BUILT_MAT ${phm_backend_built_MAT}
#define PHM_BACKEND_BUILT_HDF5 ${phm_backend_built_HDF5}
#define PHM_BACKEND_BUILT_SOUND ${phm_backend_built_SOUND}
#define PHM_BACKEND_BUILT_MPI ${phm_backend_built_MPI}
#define PHM_BACKEND_BUILT_NPZ ${phm_backend_built_NPZ}
")
  phm_depend_on_backends("${PROJECT_SOURCE_DIR}")
endfunction()

function(phm_depend_on_backends dir)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type MATCHES "^(EXECUTABLE|MODULE_LIBRARY|SHARED_LIBRARY)$" AND NOT target IN_LIST phm_backend_targets
       AND NOT target MATCHES "^phm_backend_test_")
      add_dependencies(${target} phm_backends)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    phm_depend_on_backends("${subdir}")
  endforeach()
endfunction()
