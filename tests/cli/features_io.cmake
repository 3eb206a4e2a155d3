cmake_minimum_required(VERSION 3.22)  # script mode
# `phm features` on a CWRU-style MAT-file (tests/data/features/make_cwru.py): one command to a
# table of 22 named features incl. envelope and bearing energies, several channels with prefixed
# names, and refusals as one `phm: error:` line with no output file. The values themselves are
# checked against scipy.io.loadmat + NumPy in tests/features/cwru_test.cpp (same library calls).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
set(mat "${DATA}/features/cwru_small.mat")
set(names "mean,rms,std,var,peak_to_peak,max,min,crest_factor,skewness,kurtosis,shape_factor,impulse_factor,clearance_factor,spectral_centroid,spectral_spread,spectral_kurtosis,envelope_rms,envelope_peak_frequency,ftf_energy,bpfo_energy,bpfi_energy,bsf_energy")
set(common --fs 12000 --window 1024 --hop 1024 --bearing 9,7.94,39.04 --shaft-hz 29.95 --quiet)

phm_ok("cwru one command" features --in "${mat}" --column _DE_time --features "${names}" ${common} --out f.csv)
file(STRINGS "${dir}/f.csv" lines)
list(LENGTH lines n)
if(NOT n EQUAL 5)
  message(FATAL_ERROR "f.csv: ${n} lines, expected a header and 4 windows")
endif()
list(GET lines 0 header)
string(REPLACE "," ";" expected "window_start,${names}")
string(REPLACE ";" "," expected "${expected}")
if(NOT header STREQUAL "${expected}")
  message(FATAL_ERROR "f.csv header: ${header}")
endif()

phm_ok("two channels" features --in "${mat}" --column _DE_time,_FE_time --features rms,bpfi_energy ${common}
       --out two.npy)
phm_ok("two channels csv" features --in "${mat}" --column _DE_time,_FE_time --features rms,bpfi_energy ${common}
       --out two.csv)
file(STRINGS "${dir}/two.csv" two)
list(GET two 0 header)
if(NOT header STREQUAL "window_start,X105_DE_time_rms,X105_DE_time_bpfi_energy,X105_FE_time_rms,X105_FE_time_bpfi_energy")
  message(FATAL_ERROR "two.csv header: ${header}")
endif()

phm_fails("unknown feature" "unknown feature 'rsm'.*known features are: mean, rms" bad.csv
          features --in "${mat}" --column _DE_time --features rms,rsm ${common} --out bad.csv)
phm_fails("bearing feature without bearing" "bpfo_energy.*--bearing" bad.csv
          features --in "${mat}" --column _DE_time --features bpfo_energy --fs 12000 --window 1024 --out bad.csv)
phm_fails("bad bearing" "pitch_diameter" bad.csv
          features --in "${mat}" --column _DE_time --features bpfo_energy --fs 12000 --window 1024
          --bearing 9,7.94,5 --shaft-hz 30 --out bad.csv)
phm_fails("missing channel" "X105_DE_time" bad.csv
          features --in "${mat}" --column _DE_time,_BA_time --features rms ${common} --out bad.csv)

# Streaming: the same bytes whatever the chunk size, 0 = the whole file at once (labels, a time
# column passed through, overlapping windows, kept tails, two channels, spectral and envelope).
set(csv "t,alpha,beta,mode\n")
set(seed 12345)
foreach(i RANGE 0 599)
  math(EXPR seed "(${seed} * 1103515245 + 12345) % 2147483648")
  math(EXPR a "${seed} % 20001 - 10000")
  math(EXPR b "(${seed} / 7) % 2001")
  if(i LESS 250)
    set(mode healthy)
  elseif(i LESS 430)
    set(mode fault)
  else()
    set(mode healthy)
  endif()
  string(APPEND csv "${i}e-3,${a}e-4,${b}e-3,${mode}\n")
endforeach()
file(WRITE "${dir}/long.csv" "${csv}")
foreach(variant "--window;64;--hop;40;--remainder;keep;--extended;--bands;0,100,250,500"
                "--column;alpha,beta;--window;50;--hop;50;--offset;3;--features;rms,kurtosis,envelope_rms,spectral_centroid")
  set(args ${variant})
  if(NOT "${variant}" MATCHES "--column")
    list(APPEND args --column alpha)
  endif()
  phm_ok("whole ${variant}" features --in long.csv --label-column mode --fs 1000 ${args} --chunk-rows 0 --quiet
         --out whole.csv)
  file(READ "${dir}/whole.csv" whole)
  foreach(rows 1 7 64 1000)
    phm_ok("chunks ${rows} ${variant}" features --in long.csv --label-column mode --fs 1000 ${args}
           --chunk-rows ${rows} --quiet --out streamed.csv)
    file(READ "${dir}/streamed.csv" streamed)
    if(NOT streamed STREQUAL whole)
      message(FATAL_ERROR "phm features ${variant} --chunk-rows ${rows}: output differs from the whole-file run")
    endif()
  endforeach()
endforeach()
string(REGEX MATCHALL "\n" whole_lines "${whole}")
list(LENGTH whole_lines n)
if(n LESS 10)
  message(FATAL_ERROR "the streaming comparison has only ${n} lines")
endif()
phm_fails("streamed reject" "leave .* samples over" bad.csv features --in long.csv --column alpha --label-column mode
          --fs 1000 --window 64 --remainder reject --chunk-rows 7 --quiet --out bad.csv)

# Streaming without --fs: the rate from the first rows of the uniform time column t (600 rows here,
# all within the first 1024, so the rate is the whole-file one and the bytes are the same).
foreach(rows 0 1 7 64 1000)
  phm_ok("time axis chunks ${rows}" features --in long.csv --column alpha,beta --label-column mode --window 64
         --hop 40 --extended --chunk-rows ${rows} --quiet --out axis.csv)
  file(READ "${dir}/axis.csv" axis)
  if(rows EQUAL 0)
    set(axis_whole "${axis}")
  elseif(NOT axis STREQUAL axis_whole)
    message(FATAL_ERROR "phm features without --fs, --chunk-rows ${rows}: output differs from the whole-file run")
  endif()
endforeach()
# A gap after the first 1024 rows is found in the chunk that holds it, named by its rows.
set(csv "t,x\n")
foreach(i RANGE 0 1499)
  set(t ${i})
  if(i GREATER 1299)
    math(EXPR t "${i} + 1")
  endif()
  math(EXPR v "(${i} * 37) % 101")
  string(APPEND csv "${t}e-3,${v}e-2\n")
endforeach()
file(WRITE "${dir}/gap.csv" "${csv}")
foreach(rows 0 64)
  phm_fails("gap chunks ${rows}" "time column 't' is not uniformly sampled: the step from data row 1300 to row 1301"
            bad.csv features --in gap.csv --column x --window 50 --chunk-rows ${rows} --quiet --out bad.csv)
endforeach()

# --resample: gap.csv's first 1300 rows (uniform), 1 kHz -> 2.5 kHz, are 3250 samples: 13 windows of 250.
string(REGEX MATCH "^t,x\n([^\n]*\n)+1299e-3,[^\n]*\n" head "${csv}")
file(WRITE "${dir}/short.csv" "${head}")
phm_ok("resample" features --in short.csv --column x --fs 1000 --resample 2500 --window 250 --hop 250 --features rms
       --quiet --out resampled.csv)
file(STRINGS "${dir}/resampled.csv" resampled)
list(LENGTH resampled n)
if(NOT n EQUAL 14)  # 1300 samples -> 3250: 13 windows and the header
  message(FATAL_ERROR "resampled.csv has ${n} lines: ${resampled}")
endif()
phm_fails("resample labels" "--resample cannot convert the labels" bad.csv features --in long.csv --column alpha
          --label-column mode --fs 1000 --resample 2000 --window 64 --quiet --out bad.csv)
phm_fails("resample rate" "--resample must be a positive number" bad.csv features --in short.csv --column x
          --fs 1000 --resample -5 --window 64 --quiet --out bad.csv)
