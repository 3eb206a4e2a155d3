# libFuzzer targets (fuzz/README.md). Built by the `fuzz` preset with clang:
#   cmake --preset fuzz && cmake --build --preset fuzz && scripts/fuzz
# The library is compiled with -fsanitize=fuzzer-no-link,address,undefined (PHM_FUZZ adds it to
# every target); each target links the libFuzzer driver.
foreach(target csv json_pipeline json_modes json_gmm json_lstm json_indicators json_rul json_model npy npz mat sound hdf5)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE phm::phm)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# fuzz_hdf5 also runs the internal HDF5 walk of MATLAB v7.3 files (src/io/hdf5_walk.hpp) on its input.
target_include_directories(fuzz_hdf5 PRIVATE "${PROJECT_SOURCE_DIR}/src/io")
