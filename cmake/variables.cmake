# Developer-only targets (tests, examples, benchmarks) stay behind PHM_DEVELOPER_MODE,
# so a consumer who add_subdirectory()s or installs phm never builds or sees them.
option(PHM_DEVELOPER_MODE "Build tests, examples and benchmarks; warnings are errors" OFF)
option(PHM_BUILD_TOOLS "Build the phm command line tool" ${PROJECT_IS_TOP_LEVEL})
option(PHM_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(PHM_BUILD_BENCHMARKS "Build bench/ (needs Google Benchmark)" ${PHM_DEVELOPER_MODE})
# The g++ `dev` build enforces the warnings; the clang++ sanitizer build prints its own extra
# warnings without failing, so a compiler difference never stops the sanitizer and fuzzing passes.
option(PHM_WARNINGS_AS_ERRORS "Treat warnings of phm's own targets as errors" ${PHM_DEVELOPER_MODE})
option(PHM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PHM_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; the `fuzz` and `asan` presets)" OFF)

# Our headers are SYSTEM headers for consumers: our warnings are not theirs to fix.
set(phm_warning_guard "")
if(NOT PROJECT_IS_TOP_LEVEL)
  set(phm_warning_guard SYSTEM)
endif()

include(GNUInstallDirs)

if(PHM_SANITIZE AND NOT PHM_FUZZ)  # PHM_FUZZ below brings the same sanitizers
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PHM_FUZZ)
  # Coverage instrumentation everywhere; the driver (-fsanitize=fuzzer) only in fuzz/ targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
