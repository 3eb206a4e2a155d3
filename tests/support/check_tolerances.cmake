# A ctest: rejects `Approx(...).margin(m)` without `.epsilon(0)` anywhere in tests/.
# In Catch2 2.13 such a check keeps the default relative epsilon (~1.19e-5) and so accepts far
# more than the margin it shows; tests use phm::test::IsClose (tests/support/tolerance.hpp).
# Usage: cmake -DTESTS=<tests dir> -P check_tolerances.cmake
if(NOT TESTS)
  message(FATAL_ERROR "check_tolerances: pass -DTESTS=<tests directory>")
endif()
get_filename_component(TESTS "${TESTS}" ABSOLUTE)
file(GLOB_RECURSE sources "${TESTS}/*.cpp" "${TESTS}/*.hpp")
set(offenders "")
foreach(source IN LISTS sources)
  file(STRINGS "${source}" lines REGEX "\\.margin\\(")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "\\.epsilon\\(0\\)" AND NOT line MATCHES "^ *//")
      file(RELATIVE_PATH rel "${TESTS}" "${source}")
      string(STRIP "${line}" line)
      list(APPEND offenders "${rel}: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH sources n_sources)
if(offenders)
  list(JOIN offenders "\n  " text)
  message(FATAL_ERROR "Approx().margin() without .epsilon(0) (effective tolerance is ~1.19e-5 relative; "
                      "use phm::test::IsClose):\n  ${text}")
endif()
message(STATUS "check_tolerances: ${n_sources} files, no .margin( without .epsilon(0)")
