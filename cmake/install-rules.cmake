include(CMakePackageConfigHelpers)

set(phm_install_cmakedir "${CMAKE_INSTALL_LIBDIR}/cmake/phm")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" COMPONENT phm_development)
install(TARGETS phm_phm EXPORT phmTargets
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT phm_development
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT phm_runtime
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT phm_runtime
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# The format backends (docs/io.md, "Backends"): <libdir>/phm, where the core looks for them relative
# to the binary that holds it, so the installed tree can be moved; exported as phm::io_<name>.
if(phm_backend_targets)
  install(TARGETS ${phm_backend_targets} EXPORT phmTargets
    LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/phm" COMPONENT phm_runtime)
endif()
if(PHM_BUILD_TOOLS)
  install(TARGETS phm_cli RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT phm_runtime)
endif()

install(EXPORT phmTargets NAMESPACE phm:: DESTINATION "${phm_install_cmakedir}" COMPONENT phm_development)
configure_package_config_file(cmake/phmConfig.cmake.in "${PROJECT_BINARY_DIR}/phmConfig.cmake"
  INSTALL_DESTINATION "${phm_install_cmakedir}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/phmConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/phmConfig.cmake"
  "${PROJECT_BINARY_DIR}/phmConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/FindFFTW3.cmake"
  DESTINATION "${phm_install_cmakedir}" COMPONENT phm_development)

# Examples that build from the installed package as shipped (tests/package builds and runs them):
# they include only <phm/...> headers and take their data paths as arguments.
install(FILES "${PROJECT_SOURCE_DIR}/examples/quickstart.cpp" "${PROJECT_SOURCE_DIR}/examples/cwru_health_indicator.cpp"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/phm/examples" COMPONENT phm_development)
# User extensions in user code (a wavelet, a feature, an indicator; a dynamics component), built
# and run from the install by tests/package: extension points work without the source tree.
install(FILES "${PROJECT_SOURCE_DIR}/examples/extending/user_extensions.cpp"
              "${PROJECT_SOURCE_DIR}/examples/extending/custom_component.cpp"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/phm/examples/extending" COMPONENT phm_development)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/examples/data/cwru"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/phm/examples/data" COMPONENT phm_development)
