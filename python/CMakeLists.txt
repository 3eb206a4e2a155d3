# The Python package `phm` (docs/python.md): the compiled core phm._core (one translation unit per
# library module, so two cores build it in parallel) and the pure-Python modules of python/phm/.
# Usable from the build tree (PYTHONPATH=<build>/python) and installed under PHM_PYTHON_INSTALL_DIR.
set(phm_python_build_dir "${PROJECT_BINARY_DIR}/python")
set(PHM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the package phm, relative to the prefix (Debian's layout)")

file(GLOB phm_python_bindings CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# NO_EXTRAS: no link-time optimisation (it would double the build time of the module).
pybind11_add_module(phm_python MODULE NO_EXTRAS ${phm_python_bindings})
set_target_properties(phm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${phm_python_build_dir}/phm")
target_link_libraries(phm_python PRIVATE phm::phm)
target_precompile_headers(phm_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src/common.hpp")
phm_set_warnings(phm_python)

# The pure-Python part is copied next to the extension (configure_file re-copies on change).
file(GLOB_RECURSE phm_python_sources CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
     "${CMAKE_CURRENT_SOURCE_DIR}/phm/*.py")
foreach(source IN LISTS phm_python_sources)
  configure_file("${source}" "${phm_python_build_dir}/${source}" COPYONLY)
endforeach()

if(PHM_INSTALL)
  install(TARGETS phm_python LIBRARY DESTINATION "${PHM_PYTHON_INSTALL_DIR}/phm" COMPONENT phm_python)
  install(DIRECTORY phm/ DESTINATION "${PHM_PYTHON_INSTALL_DIR}/phm" COMPONENT phm_python
          FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
endif()

# pytest, one ctest per test file (dev builds only; never under the sanitizers, see above).
if(PHM_DEVELOPER_MODE AND BUILD_TESTING)
  set(phm_python_cli "")
  if(TARGET phm_cli)
    set(phm_python_cli "$<TARGET_FILE:phm_cli>")  # parity tests compare with the command line tool
  endif()
  file(GLOB phm_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(test_file IN LISTS phm_python_tests)
    get_filename_component(test_name "${test_file}" NAME_WE)
    add_test(NAME "python: ${test_name}"
      COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${phm_python_build_dir}"
              "PHM_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data" "PHM_CLI=${phm_python_cli}"
              "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}")
    set_tests_properties("python: ${test_name}" PROPERTIES LABELS python)
  endforeach()
  if(PHM_INSTALL)
    add_test(NAME "python: cmake --install to a temporary prefix, import phm from there"
      COMMAND "${CMAKE_COMMAND}" -DPHM_BUILD_DIR=${PROJECT_BINARY_DIR}
              -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_check -DPYTHON=${Python3_EXECUTABLE}
              -DSUBDIR=${PHM_PYTHON_INSTALL_DIR} -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/install.cmake")
    set_tests_properties("python: cmake --install to a temporary prefix, import phm from there"
                         PROPERTIES LABELS python)
  endif()
endif()
