cmake_minimum_required(VERSION 3.22)  # script mode
# `phm reproduce --signal` on a user's recording (the reduced scenario's own signals, relabelled
# with names that gnuplot's enhanced text would mangle): the report uses the user's column name,
# says why the paper's claims are not checked, and has no "§3 Simulation" section. (The figures
# are drawn in gnuplot's noenhanced mode so that "Ball_007" stays literal; the scripts are not
# kept, so that is checked by looking at the PNGs, not here.)
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
phm_ok("simulated" reproduce --config "${CONFIG}" --quiet --out sim)
file(READ "${dir}/sim/signals.csv" signals)
string(REGEX REPLACE "(^|\n)M0," "\\1Ball_007," signals "${signals}")
string(REGEX REPLACE "(^|\n)M9," "\\1Outer^{21}," signals "${signals}")
file(WRITE "${dir}/user.csv" "${signals}")
phm_ok("user's recording" reproduce --config "${CONFIG}" --signal user.csv --column alpha --label-column mode
       --healthy Ball_007,M1,M2 --fs 1000 --quiet --out user)
file(READ "${dir}/user/report.md" report)
foreach(needle "## Input signal" "Not checked: the paper's claims concern its simulated robot" "Signal 'alpha'"
               "Ball_007" "max |alpha|")
  string(FIND "${report}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "report.md of a user's recording lacks '${needle}'")
  endif()
endforeach()
foreach(absent "§3 Simulation" "**reproduced**" "Load angular acceleration")
  string(FIND "${report}" "${absent}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "report.md of a user's recording has '${absent}'")
  endif()
endforeach()
