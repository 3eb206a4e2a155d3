cmake_minimum_required(VERSION 3.22)  # script mode
# `phm cwt --frames` streamed (docs/io.md, "Streaming"): the input read in chunks and the frames
# transformed block by block. (1) Any --chunk-rows gives the same bytes as the whole file read at
# once, for one block and for many; (2) many blocks agree with one block (the whole-file
# transform) within 1e-3 on both paths (docs/io.md, "Streaming": what lies beyond the margin still
# reaches the frames through the spectra cut at 0 Hz and at Nyquist; measured 1.7e-4 here), and
# within 4e-9 for scales whose band lies below Nyquist;
# (3) .npy output; refusals as one `phm: error:` line.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

# 3000 samples at 1 kHz: a pseudo-random signal plus a 50 Hz square-ish tone, with a time column.
set(csv "t,x\n")
set(seed 777)
foreach(i RANGE 0 2999)
  math(EXPR seed "(${seed} * 1103515245 + 12345) % 2147483648")
  math(EXPR v "${seed} % 2001 - 1000")
  math(EXPR phase "${i} % 20")
  if(phase LESS 10)
    math(EXPR v "${v} + 3000")
  endif()
  string(APPEND csv "${i}e-3,${v}e-3\n")
endforeach()
file(WRITE "${dir}/sig.csv" "${csv}")
set(common --column x --fmin 20 --fmax 400 --voices 4 --window 100 --hop 50 --quiet)

# Fixed-point value of a decimal number in units of 1e-9 (frame values are in [0, 20)).
function(nano value out)
  if(value MATCHES "e-")
    set(${out} 0 PARENT_SCOPE)  # below 1e-9 x 10 in every frame of this signal
    return()
  endif()
  string(REGEX MATCH "^([0-9]+)(\\.([0-9]*))?$" m "${value}")
  if(m STREQUAL "")
    message(FATAL_ERROR "unexpected number '${value}'")
  endif()
  set(int "${CMAKE_MATCH_1}")
  string(SUBSTRING "${CMAKE_MATCH_3}000000000" 0 9 frac)
  string(REGEX REPLACE "^0+([0-9])" "\\1" frac "${frac}")
  math(EXPR n "${int} * 1000000000 + ${frac}")
  set(${out} ${n} PARENT_SCOPE)
endfunction()

# Every number of a.csv within `tol_nano` x 1e-9 of b.csv's; same header and row count.
function(expect_close a b tol_nano what)
  file(STRINGS "${dir}/${a}" la)
  file(STRINGS "${dir}/${b}" lb)
  list(LENGTH la na)
  list(LENGTH lb nb)
  if(NOT na EQUAL nb OR na LESS 20)
    message(FATAL_ERROR "${what}: ${na} vs ${nb} lines")
  endif()
  list(GET la 0 ha)
  list(GET lb 0 hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${what}: headers differ: ${ha} / ${hb}")
  endif()
  set(worst 0)
  math(EXPR last "${na} - 1")
  foreach(r RANGE 1 ${last})
    list(GET la ${r} ra)
    list(GET lb ${r} rb)
    string(REPLACE "," ";" ra "${ra}")
    string(REPLACE "," ";" rb "${rb}")
    list(LENGTH ra cols)
    math(EXPR lastc "${cols} - 1")
    foreach(c RANGE 0 ${lastc})
      list(GET ra ${c} va)
      list(GET rb ${c} vb)
      nano("${va}" xa)
      nano("${vb}" xb)
      math(EXPR d "${xa} - ${xb}")
      if(d LESS 0)
        math(EXPR d "-${d}")
      endif()
      if(d GREATER worst)
        set(worst ${d})
      endif()
    endforeach()
  endforeach()
  if(worst GREATER ${tol_nano})
    message(FATAL_ERROR "${what}: largest difference ${worst}e-9 > ${tol_nano}e-9")
  endif()
  message(STATUS "${what}: largest difference ${worst}e-9 (tolerance ${tol_nano}e-9)")
endfunction()

foreach(mode "--exact" "")
  # One block: the whole-file transform.
  phm_ok("whole ${mode}" cwt --in sig.csv ${common} ${mode} --frames --chunk-rows 0 --out whole.csv)
  file(READ "${dir}/whole.csv" whole)
  foreach(blocks 0 3)  # 0: the default block, longer than this signal; 3 windows: 19 blocks
    phm_ok("blocks ${blocks} ${mode}" cwt --in sig.csv ${common} ${mode} --frames --chunk-rows 0
           --block-windows ${blocks} --out ref.csv)
    file(READ "${dir}/ref.csv" ref)
    foreach(rows 1 7 64 1000)
      phm_ok("chunks ${rows} ${mode}" cwt --in sig.csv ${common} ${mode} --frames --chunk-rows ${rows}
             --block-windows ${blocks} --out streamed.csv)
      file(READ "${dir}/streamed.csv" streamed)
      if(NOT streamed STREQUAL ref)
        message(FATAL_ERROR "cwt --frames ${mode} --block-windows ${blocks} --chunk-rows ${rows}: output differs")
      endif()
    endforeach()
  endforeach()
  # ref.csv is the 3-window-block run here; the multi-rate path evaluates every block on the
  # whole-file decimation grid, so it agrees as closely as the exact one (measured 1.7e-4, at the
  # scales whose band reaches Nyquist).
  expect_close(ref.csv whole.csv 1000000 "19 blocks vs whole ${mode}")
endforeach()

# Scales whose band lies below Nyquist (20-250 Hz, where |psi^| >= 1e-4 of its peak): the
# kernels' tails are the wavelet's cut at 0 Hz (1.5e-8 of the peak for Morlet 6) and many blocks
# agree with one block within 4e-9 (docs/io.md; measured 1.0e-9), on both paths, for blocks of 3,
# 5, 7 and 16 windows of hop 50 (150 to 800 samples; 150, 250 and 350 are not multiples of the
# factor 4 that the 20 Hz scale gets; the blocks are aligned to it internally).
set(low --column x --fmin 20 --fmax 250 --voices 4 --window 100 --hop 50 --quiet)
foreach(mode "--exact" "")
  phm_ok("whole low ${mode}" cwt --in sig.csv ${low} ${mode} --frames --chunk-rows 0 --out whole_low.csv)
  foreach(blocks 3 5 7 16)
    phm_ok("low blocks ${blocks} ${mode}" cwt --in sig.csv ${low} ${mode} --frames --chunk-rows 97
           --block-windows ${blocks} --out blocks_low.csv)
    expect_close(blocks_low.csv whole_low.csv 4 "20-250 Hz, blocks of ${blocks} windows vs whole ${mode}")
  endforeach()
endforeach()
phm_ok("default block is whole" cwt --in sig.csv ${common} --frames --out default.csv)
file(READ "${dir}/default.csv" d)
if(NOT d STREQUAL whole)
  message(FATAL_ERROR "the default block of a short signal is not the whole-file transform")
endif()
# Threads over scales: the same bytes for any thread count (0 = every core), one block or many.
foreach(blocks 0 3)
  phm_ok("threads 1 blocks ${blocks}" cwt --in sig.csv ${common} --frames --block-windows ${blocks} --out t1.csv)
  file(READ "${dir}/t1.csv" t1)
  foreach(threads 3 0)
    phm_ok("threads ${threads} blocks ${blocks}" cwt --in sig.csv ${common} --frames --block-windows ${blocks}
           --threads ${threads} --out tn.csv)
    file(READ "${dir}/tn.csv" tn)
    if(NOT tn STREQUAL t1)
      message(FATAL_ERROR "cwt --frames --threads ${threads} --block-windows ${blocks}: output differs from 1 thread")
    endif()
  endforeach()
endforeach()

# The rate from the time column, .npy out, and the refusals.
phm_ok("npy out" cwt --in sig.csv ${common} --frames --out frames.npy)
file(SIZE "${dir}/frames.npy" size)
if(size LESS 9440 OR size GREATER 13536)  # 59 windows x 20 float64 columns, then the header
  message(FATAL_ERROR "frames.npy has ${size} bytes")
endif()
string(REPLACE "1500e-3," "1502e-3," gap "${csv}")
file(WRITE "${dir}/gap.csv" "${gap}")
phm_fails("gap" "not uniformly sampled.*row 1500 to row 1501" bad.csv cwt --in gap.csv ${common} --frames
          --chunk-rows 64 --out bad.csv)
phm_fails("too short" "at least --window = 5000" bad.csv cwt --in sig.csv --column x --fmin 20 --fmax 400 --frames
          --window 5000 --quiet --out bad.csv)
string(REGEX REPLACE "(^|\n)[^,\n]*," "\\1" untimed "${csv}")
file(WRITE "${dir}/untimed.csv" "${untimed}")
phm_fails("no rate" "sampling rate is unknown.*--fs" bad.csv cwt --in untimed.csv ${common} --frames --out bad.csv)
phm_fails("remove mean" "--remove-mean" bad.csv cwt --in sig.csv ${common} --frames --remove-mean --out bad.csv)
