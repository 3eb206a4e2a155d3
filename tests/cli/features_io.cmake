cmake_minimum_required(VERSION 3.22)  # script mode
# `phm features` on a CWRU-style MAT-file (tests/data/features/make_cwru.py): one command to a
# table of 22 named features incl. envelope and bearing energies, several channels with prefixed
# names, and refusals as one `phm: error:` line with no output file. The values themselves are
# checked against scipy.io.loadmat + NumPy in tests/features/cwru_test.cpp (same library calls).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
set(mat "${DATA}/features/cwru_small.mat")
set(names "mean,rms,std,var,peak_to_peak,max,min,crest_factor,skewness,kurtosis,shape_factor,impulse_factor,clearance_factor,spectral_centroid,spectral_spread,spectral_kurtosis,envelope_rms,envelope_peak_frequency,ftf_energy,bpfo_energy,bpfi_energy,bsf_energy")
set(common --fs 12000 --window 1024 --hop 1024 --bearing 9,7.94,39.04 --shaft-hz 29.95 --quiet)

function(phm_fails name pattern file)
  phm_run(${ARGN})
  phm_check_error("${name}" "${pattern}")
  if(EXISTS "${dir}/${file}")
    message(FATAL_ERROR "${name}: a failed run left ${file}")
  endif()
endfunction()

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
