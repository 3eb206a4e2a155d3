# Each examples/<name>.cpp is one documented program (built in developer mode only).
file(GLOB phm_examples CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS phm_examples)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(example_${name} "${source}")
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME "${name}"
                        RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
  target_link_libraries(example_${name} PRIVATE phm::phm)
  phm_set_warnings(example_${name})
endforeach()
add_subdirectory(phm2012)

# The MSL Rotational examples (examples/msl) and the user-defined component (examples/extending).
foreach(source msl/msl_examples.cpp extending/custom_component.cpp)
  get_filename_component(name "${source}" NAME_WE)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${source}")
    add_executable(example_${name} "${source}")
    set_target_properties(example_${name} PROPERTIES OUTPUT_NAME "${name}" RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
    target_link_libraries(example_${name} PRIVATE phm::phm)
    phm_set_warnings(example_${name})
  endif()
endforeach()

# User-defined wavelet, feature and health indicator (examples/extending/user_extensions.cpp),
# built and run as a test.
add_executable(example_user_extensions extending/user_extensions.cpp)
set_target_properties(example_user_extensions PROPERTIES OUTPUT_NAME "user_extensions"
                      RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
target_link_libraries(example_user_extensions PRIVATE phm::phm)
phm_set_warnings(example_user_extensions)
add_test(NAME "examples: user-defined wavelet, feature and health indicator" COMMAND example_user_extensions)
set_tests_properties("examples: user-defined wavelet, feature and health indicator" PROPERTIES LABELS examples)
