cmake_minimum_required(VERSION 3.22)  # script mode: modern policies (quoted arguments are not variables)
# Installs the build tree to a scratch prefix, then configures, builds and runs the
# consumer project against it with nothing but find_package(phm REQUIRED).
set(prefix "${PHM_WORK_DIR}/prefix")
file(REMOVE_RECURSE "${PHM_WORK_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${PHM_BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(examples "${prefix}/share/phm/examples")
foreach(file include/phm/phm.hpp lib/cmake/phm/phmConfig.cmake lib/phm/libphm_io_mat.so lib/phm/libphm_io_hdf5.so
             lib/phm/libphm_io_sound.so lib/cmake/phm/phmConfigVersion.cmake bin/phm
             share/phm/examples/quickstart.cpp share/phm/examples/cwru_health_indicator.cpp
             share/phm/examples/data/cwru/cwru_48k_drive_end_1hp_features.csv
             share/phm/examples/extending/user_extensions.cpp share/phm/examples/extending/custom_component.cpp)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install tree lacks ${file}")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${PHM_CONSUMER_SOURCE}" -B "${PHM_WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                        -DCMAKE_BUILD_TYPE=Release -DPHM_INSTALLED_EXAMPLES=${examples}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${PHM_WORK_DIR}/build" --parallel 2 RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
# The consumer reads a .mat file through the installed module only (docs/io.md, "Backends").
set(ENV{PHM_BACKEND_PATH} "${prefix}/lib/phm")
set(ENV{PHM_BACKEND_PATH_ONLY} "1")
execute_process(COMMAND "${PHM_WORK_DIR}/build/consumer" "${PHM_MAT_FILE}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
unset(ENV{PHM_BACKEND_PATH})
unset(ENV{PHM_BACKEND_PATH_ONLY})
message(STATUS "consumer printed: ${out}")
if(rc OR NOT out MATCHES "phm " OR NOT out MATCHES "mat X097_DE_time [0-9]+")
  message(FATAL_ERROR "the consumer failed (${rc}): ${out}${err}")
endif()
# The installed tool finds the installed modules beside it, before the build tree's.
execute_process(COMMAND "${prefix}/bin/phm" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out MATCHES "[0-9]+\\.[0-9]+\\.[0-9]+" OR NOT out MATCHES "\\.mat: libphm_io_mat\\.so \\([^)]*\\) from ${prefix}/lib/phm")
  message(FATAL_ERROR "the installed phm tool failed (${rc}) or did not load its modules from ${prefix}/lib/phm: ${out}")
endif()
# The MPI executor's module, when built (docs/sweep.md, "Building"): installed beside the format
# backends and found there by the installed tool.
if(PHM_MPI_MODULE)
  if(NOT EXISTS "${prefix}/lib/phm/libphm_sweep_mpi.so" OR NOT out MATCHES "\nMPI: libphm_sweep_mpi\\.so \\([^)]*\\) from ${prefix}/lib/phm")
    message(FATAL_ERROR "the installed phm tool did not load the MPI module from ${prefix}/lib/phm: ${out}")
  endif()
endif()
# The installed examples run as shipped: the CWRU data path is an argument.
execute_process(COMMAND "${PHM_WORK_DIR}/build/cwru_health_indicator"
                        "${examples}/data/cwru/cwru_48k_drive_end_1hp_features.csv" "${PHM_WORK_DIR}/cwru"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT EXISTS "${PHM_WORK_DIR}/cwru/cwru_classes.csv" OR NOT EXISTS "${PHM_WORK_DIR}/cwru/cwru_windows.csv")
  message(FATAL_ERROR "the installed cwru_health_indicator failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND "${PHM_WORK_DIR}/build/cwru_health_indicator" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "usage: cwru_health_indicator")
  message(FATAL_ERROR "cwru_health_indicator without a data path: rc ${rc}, ${err}")
endif()
# User extensions through the installed package: the concepts' own checks (each line "ok"/"FAIL",
# non-zero exit on a failure) and a user-defined dynamics component simulated to the end.
execute_process(COMMAND "${PHM_WORK_DIR}/build/user_extensions" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR out MATCHES "FAIL")
  message(FATAL_ERROR "the installed user_extensions failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND "${PHM_WORK_DIR}/build/custom_component" "${PHM_WORK_DIR}/custom_component.csv"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "^status ok" OR NOT EXISTS "${PHM_WORK_DIR}/custom_component.csv")
  message(FATAL_ERROR "the installed custom_component failed (${rc}): ${out}${err}")
endif()
