# One Catch2 main, compiled once, linked into one test binary per module.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(phm_catch_main STATIC support/catch_main.cpp)
target_link_libraries(phm_catch_main PUBLIC Catch2::Catch2)
target_compile_features(phm_catch_main PUBLIC cxx_std_20)  # clang++ defaults to C++14: Catch2 would drop its std::string_view printer
target_include_directories(phm_catch_main PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(phm_catch_main PUBLIC PHM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# tests/<module>/*.cpp -> phm_<module>_tests; a new module only adds its folder.
file(GLOB phm_test_dirs LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(module IN LISTS phm_test_dirs)
  if(module MATCHES "^(support|package|data)$" OR NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${module}")
    continue()
  endif()
  file(GLOB module_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp")
  if(NOT module_sources)
    continue()
  endif()
  set(target phm_${module}_tests)
  add_executable(${target} ${module_sources})
  target_link_libraries(${target} PRIVATE phm::phm phm_catch_main)
  phm_set_warnings(${target})
  catch_discover_tests(${target} TEST_PREFIX "${module}: " PROPERTIES LABELS "${module}"
                       DISCOVERY_MODE PRE_TEST)
endforeach()

# tests/io/backend_test.cpp (docs/io.md, "Backends"): modules of another build and of another ABI, each
# named like the real .mat module in a folder of its own; and where the real modules are.
if(TARGET phm_io_tests AND TARGET phm_io_mat)
  foreach(kind stamp abi)
    set(stale phm_backend_test_stale_${kind})
    add_library(${stale} MODULE io/backend_stale/stale_module.cpp)
    set_target_properties(${stale} PROPERTIES OUTPUT_NAME phm_io_mat PREFIX "lib"
                          LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/backend_stale_${kind}")
    target_link_libraries(${stale} PRIVATE phm::phm)
    target_link_options(${stale} PRIVATE -Wl,--as-needed)
    add_dependencies(phm_io_tests ${stale})
  endforeach()
  target_compile_definitions(phm_backend_test_stale_abi PRIVATE PHM_STALE_ABI)
  target_compile_definitions(phm_io_tests PRIVATE
    PHM_BACKEND_TEST_MODULE_DIR="${phm_backend_module_dir}"
    PHM_BACKEND_TEST_STALE_STAMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/backend_stale_stamp"
    PHM_BACKEND_TEST_STALE_ABI_DIR="${CMAKE_CURRENT_BINARY_DIR}/backend_stale_abi")
endif()

# tests/sweep/mpi_module_test.cpp (docs/sweep.md, "Building"): the MPI module from the library; the
# run on one rank in a process of its own (MPI_Init once; Open MPI's allocations are no leak of ours).
if(TARGET phm_sweep_tests AND TARGET phm_sweep_mpi)
  target_compile_definitions(phm_sweep_tests PRIVATE PHM_MPI_TEST_MODULE_DIR="${phm_backend_module_dir}")
  add_test(NAME "sweep: MPI module on one rank, records as on threads, sink exception crosses back"
           COMMAND phm_sweep_tests "[mpi_run]" --warn NoTests)  # fails if the tag matches nothing
  set_tests_properties("sweep: MPI module on one rank, records as on threads, sink exception crosses back"
                       PROPERTIES LABELS sweep ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# Tolerances as written: no Approx().margin() that silently keeps Catch2's relative epsilon.
add_test(NAME "support: no Approx().margin() without .epsilon(0) in tests/"
  COMMAND "${CMAKE_COMMAND}" -DTESTS=${CMAKE_CURRENT_SOURCE_DIR} -P "${CMAKE_CURRENT_SOURCE_DIR}/support/check_tolerances.cmake")
set_tests_properties("support: no Approx().margin() without .epsilon(0) in tests/" PROPERTIES LABELS support)

# The installed package, consumed by a tiny project through find_package(phm).
if(PHM_INSTALL AND NOT PHM_SANITIZE)
  add_test(NAME "package: consumer builds against the installed tree"
    COMMAND "${CMAKE_COMMAND}"
      -DPHM_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DPHM_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
      -DPHM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
      -DPHM_MAT_FILE=${CMAKE_CURRENT_SOURCE_DIR}/data/io/cwru_like.mat
      -DPHM_MPI_MODULE=$<TARGET_EXISTS:phm_sweep_mpi>
      -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake")
  set_tests_properties("package: consumer builds against the installed tree" PROPERTIES LABELS package)
endif()

# Every public module header compiles on its own (one generated translation unit each).
file(GLOB phm_public_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/phm/*.hpp")
set(phm_header_tus "")
foreach(header IN LISTS phm_public_headers)
  get_filename_component(name "${header}" NAME_WE)
  set(tu "${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.cpp")
  file(CONFIGURE OUTPUT "${tu}" CONTENT "#include <phm/${name}.hpp>\n#include <phm/${name}.hpp>  // guarded twice\n")
  list(APPEND phm_header_tus "${tu}")
endforeach()
add_library(phm_header_check OBJECT ${phm_header_tus})
target_link_libraries(phm_header_check PRIVATE phm::phm)
phm_set_warnings(phm_header_check)

# `phm reproduce` end to end on the reduced scenario: the report folder and its files.
if(PHM_BUILD_TOOLS)
  add_test(NAME "reproduce: report folder of the reduced scenario"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli>
      -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/pipeline/small.json
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reproduce_small
      -P "${CMAKE_CURRENT_SOURCE_DIR}/pipeline/reproduce.cmake")
  set_tests_properties("reproduce: report folder of the reduced scenario" PROPERTIES LABELS pipeline)
endif()

# The command line tool: help, a pipeline through every subcommand, bad input.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: subcommands, errors as one line, no partial files"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/cli.cmake")
  set_tests_properties("cli: subcommands, errors as one line, no partial files" PROPERTIES LABELS cli)
  add_test(NAME "cli: hostile input and faults (output policy, usage errors, limits, interrupts)"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_hostile
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile.cmake")
  set_tests_properties("cli: hostile input and faults (output policy, usage errors, limits, interrupts)"
                       PROPERTIES LABELS cli)
  add_test(NAME "cli: every resource limit refused at once with its estimate"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_hostile_limits
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_limits.cmake")
  set_tests_properties("cli: every resource limit refused at once with its estimate" PROPERTIES LABELS cli)
endif()

# Format backends from the command line: missing modules, a moved tree, --version (docs/io.md, "Backends").
if(PHM_BUILD_TOOLS AND TARGET phm_io_mat AND TARGET phm_io_hdf5 AND TARGET phm_io_sound AND TARGET phm_io_npz)
  add_test(NAME "cli: format backends missing, moved with the tool, listed by --version"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/backend_work
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DMODULES=${phm_backend_module_dir}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/backend.cmake")
  set_tests_properties("cli: format backends missing, moved with the tool, listed by --version" PROPERTIES LABELS cli)
endif()

# The MPI module from the command line: not mapped on threads, moved with the tool, missing (docs/sweep.md, "Building").
if(PHM_BUILD_TOOLS AND TARGET phm_sweep_mpi)
  add_test(NAME "cli: MPI module not mapped on threads, opened by --mpi on, moved with the tool, missing"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi_module_work
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DMODULES=${phm_backend_module_dir}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_module.cmake")
  set_tests_properties("cli: MPI module not mapped on threads, opened by --mpi on, moved with the tool, missing"
                       PROPERTIES LABELS "cli;sweep")
endif()

# `phm rul`: fit/predict round trips on snapshot folders and long tables, bad input.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: rul fit/predict round trips, errors as one line, no partial files"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/rul_work
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/rul.cmake")
  set_tests_properties("cli: rul fit/predict round trips, errors as one line, no partial files" PROPERTIES LABELS cli)
endif()

# `phm simulate --model`: a component model file (phm.dynamics.model) to CSV, bad files.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: simulate --model runs a component model file, errors as one line"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/model_work
      -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/model.cmake")
  set_tests_properties("cli: simulate --model runs a component model file, errors as one line" PROPERTIES LABELS cli)
endif()

# `phm features` on a CWRU-style MAT-file: named, envelope and bearing features, several channels.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: features from a CWRU-style .mat, by name, several channels"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/features_io_work
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/features_io.cmake")
  set_tests_properties("cli: features from a CWRU-style .mat, by name, several channels" PROPERTIES LABELS cli)
  add_test(NAME "cli: cwt frames streamed in chunks and blocks"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cwt_stream_work
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/cwt_stream.cmake")
  set_tests_properties("cli: cwt frames streamed in chunks and blocks" PROPERTIES LABELS cli)
  add_test(NAME "cli: report on a user's recording"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_user_work
      -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/pipeline/small.json -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/report_user.cmake")
  set_tests_properties("cli: report on a user's recording" PROPERTIES LABELS cli)
  add_test(NAME "cli: report figures of 50 segments: literal text, thinned tics and legends"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_gnuplot_work
      -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/pipeline/small.json -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/report_gnuplot.cmake")
  set_tests_properties("cli: report figures of 50 segments: literal text, thinned tics and legends" PROPERTIES LABELS cli)
  add_test(NAME "cli: Ctrl-C while gnuplot renders a figure: exit 130, nothing left"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/interrupt_gnuplot_work
      -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/pipeline/small.json -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt_gnuplot.cmake")
  set_tests_properties("cli: Ctrl-C while gnuplot renders a figure: exit 130, nothing left" PROPERTIES LABELS cli TIMEOUT 300)
endif()

# Outputs of the tool that library tests reload (gmm --standardize, lstm --standardize), byte for byte.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: the tool still writes the outputs the library tests reload"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_reloaded_fixtures
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/reloaded_fixtures.cmake")
  set_tests_properties("cli: the tool still writes the outputs the library tests reload" PROPERTIES LABELS cli)
endif()

# Every subcommand's failures as a table: exit 2 / 1, one line, existing outputs untouched.
if(PHM_BUILD_TOOLS)
  add_test(NAME "cli: failures of every subcommand (usage 2, data 1, one line, outputs untouched)"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_failures
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/failures.cmake")
  set_tests_properties("cli: failures of every subcommand (usage 2, data 1, one line, outputs untouched)" PROPERTIES LABELS cli)
endif()

# `phm sweep`: threads vs MPI ranks byte-identical, resume, failing points (docs/sweep.md).
if(PHM_BUILD_TOOLS)
  set(phm_sweep_mpiexec "")
  if(PHM_HAVE_MPI AND MPIEXEC_EXECUTABLE)
    set(phm_sweep_mpiexec "${MPIEXEC_EXECUTABLE}")
  endif()
  add_test(NAME "cli: sweep on 1/2 threads and 2 MPI ranks identical, resume, failing points"
    COMMAND "${CMAKE_COMMAND}" -DPHM=$<TARGET_FILE:phm_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sweep_work
      -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DMPIEXEC=${phm_sweep_mpiexec} -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.cmake")
  set_tests_properties("cli: sweep on 1/2 threads and 2 MPI ranks identical, resume, failing points" PROPERTIES LABELS "cli;sweep")
endif()

# Style: no function over 80 lines in the library and the tool (scripts/check-function-length,
# a brace-matching scan; docs/architecture.md). Source text only, so once (not again under ASan).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND AND NOT PHM_SANITIZE)
  add_test(NAME "style: no function over 80 lines in include/, src/, examples/phm/"
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/scripts/check-function-length" --max 80
      --root "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/include" "${PROJECT_SOURCE_DIR}/src"
      "${PROJECT_SOURCE_DIR}/examples/phm")
  set_tests_properties("style: no function over 80 lines in include/, src/, examples/phm/" PROPERTIES LABELS style)
endif()
