# The `phm` command line tool. Each subcommand lives in its own cmd_<name>.cpp and
# registers itself (see command.hpp), so adding one means adding one file.
find_package(CLI11 2.1 REQUIRED)
file(GLOB phm_cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(phm_cli ${phm_cli_sources})
set_target_properties(phm_cli PROPERTIES OUTPUT_NAME phm RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_link_libraries(phm_cli PRIVATE phm::phm CLI11::CLI11)
phm_set_warnings(phm_cli)
# `phm sweep` under mpirun opens the MPI module libphm_sweep_mpi.so (docs/sweep.md): no MPI link.
