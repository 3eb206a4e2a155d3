# bench/<module>.cpp -> bench_<module> (Google Benchmark). Never run in CI: see scripts/bench.
find_package(benchmark REQUIRED)
file(GLOB phm_benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS phm_benches)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(bench_${name} "${source}")
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
  target_link_libraries(bench_${name} PRIVATE phm::phm benchmark::benchmark)
endforeach()
