# The IEEE PHM 2012 prognostic challenge protocol on the FEMTO / PRONOSTIA bearings (docs/phm2012.md).
add_executable(example_phm2012 phm2012.cpp)
set_target_properties(example_phm2012 PROPERTIES OUTPUT_NAME phm2012_challenge RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
target_link_libraries(example_phm2012 PRIVATE phm::phm)
target_include_directories(example_phm2012 PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
phm_set_warnings(example_phm2012)
