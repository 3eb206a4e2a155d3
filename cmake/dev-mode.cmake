# Developer-only targets: tests, examples, benchmarks. Never part of the package.
include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(examples)
if(PHM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
