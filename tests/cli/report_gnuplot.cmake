cmake_minimum_required(VERSION 3.22)  # script mode
# The gnuplot scripts of `phm reproduce --signal` on a user's recording cut into 50 segments, one
# of them named "Ball_007" (docs/reproduce.md): (1) every script sets the noenhanced terminal, so
# text from data stays literal (enhanced text would print "007" as a subscript), and the name
# appears quoted as it is; (2) tics and legends are thinned to every ceil(50/12) = 5th segment and
# the last (11 of 50), so that they stay readable. gnuplot itself is replaced by a stand-in on PATH
# that keeps each script and writes an empty PNG where the script asks, so no gnuplot is needed.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
phm_ok("simulated" reproduce --config "${CONFIG}" --quiet --out sim)

# 50 segments of 1,500 samples (the LSTM needs 10 windows per segment), cut from the simulated α.
file(STRINGS "${dir}/sim/signals.csv" rows)
list(REMOVE_AT rows 0)
list(TRANSFORM rows REPLACE "^[^,]*,[^,]*," "")
list(LENGTH rows available)
set(csv "segment,alpha\n")
set(names "")
foreach(s RANGE 0 49)
  if(s EQUAL 0)
    set(name "Ball_007")
  elseif(s LESS 10)
    set(name "S0${s}")
  else()
    set(name "S${s}")
  endif()
  list(APPEND names "${name}")
  math(EXPR begin "(${s} * 577) % (${available} - 1500)")
  list(SUBLIST rows ${begin} 1500 segment)
  list(TRANSFORM segment PREPEND "${name},")
  list(JOIN segment "\n" text)
  string(APPEND csv "${text}\n")
endforeach()
file(WRITE "${dir}/user.csv" "${csv}")

file(MAKE_DIRECTORY "${dir}/bin" "${dir}/scripts")
file(WRITE "${dir}/bin/gnuplot" "#!/bin/sh\n# Stand-in for gnuplot: keeps the script, writes an empty PNG at its output.\n"
     "cp \"$1\" \"${dir}/scripts/\"\n"
     "out=$(sed -n \"s/^set output '\\\\(.*\\\\)'\$/\\\\1/p\" \"$1\" | head -n 1)\n"
     ": > \"$out\"\n")
file(CHMOD "${dir}/bin/gnuplot" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
set(ENV{PATH} "${dir}/bin:$ENV{PATH}")
phm_ok("50 segments" reproduce --config "${CONFIG}" --signal user.csv --column alpha --label-column segment
       --healthy Ball_007,S01,S02,S03,S04,S05,S06,S07 --fs 1000 --quiet --out user)

file(GLOB scripts "${dir}/scripts/*.gp")
list(LENGTH scripts n_scripts)
if(n_scripts LESS 6)
  message(FATAL_ERROR "expected the scripts of at least 6 figures, got ${n_scripts}: ${scripts}")
endif()
foreach(script ${scripts})
  file(READ "${script}" gp)
  if(NOT gp MATCHES "^set terminal pngcairo noenhanced ")
    message(FATAL_ERROR "${script}: does not start with the noenhanced terminal (text from data would be mangled)")
  endif()
endforeach()

# The labels of a tic list "set xtics ('a' 0, 'b' 5, ...)" of a figure's script.
function(tic_labels figure out)
  file(READ "${dir}/scripts/${figure}.png.gp" gp)
  string(REGEX MATCH "\nset xtics \\(([^\n]*)\\)\n" line "${gp}")
  if(line STREQUAL "")
    message(FATAL_ERROR "${figure}: no tic list")
  endif()
  string(REGEX MATCHALL "'[^']*'" labels "${CMAKE_MATCH_1}")
  set(${out} "${labels}" PARENT_SCOPE)
endfunction()

# Every 5th of the 50 segments and the last: 11 labels.
set(expected "")
foreach(s 0 5 10 15 20 25 30 35 40 45 49)
  list(GET names ${s} name)
  list(APPEND expected "'${name}'")
endforeach()
foreach(figure fig6_hi fig7_rul fig8_lstm)
  tic_labels(${figure} labels)
  if(NOT labels STREQUAL expected)
    message(FATAL_ERROR "${figure}: tics ${labels}, expected the thinned ${expected}")
  endif()
endforeach()
foreach(figure fig4_pca fig6_hi)
  file(READ "${dir}/scripts/${figure}.png.gp" gp)
  string(REGEX MATCHALL "using 1:2 with [^\n,]* title '(Ball_007|S[0-9][0-9])'" named "${gp}")
  string(REGEX MATCHALL "using 1:2 with [^\n,]* title ''" unnamed "${gp}")
  list(LENGTH named n_named)
  list(LENGTH unnamed n_unnamed)
  if(NOT n_named EQUAL 11 OR NOT n_unnamed EQUAL 39)
    message(FATAL_ERROR "${figure}: ${n_named} segments named in the legend and ${n_unnamed} unnamed, expected 11 and 39")
  endif()
  string(FIND "${gp}" " title 'Ball_007'" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${figure}: the legend does not name 'Ball_007' literally")
  endif()
endforeach()
