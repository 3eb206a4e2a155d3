cmake_minimum_required(VERSION 3.23)
# Resource limits (docs/error_handling.md, "Limits"; issue #15 goal "every refusal of an oversized
# request takes < 1 s and allocates nothing large"): each refusal is one `phm: error:` line that
# gives the estimate, exit 1, no output file, under 1 s of wall time. The limits checked here are
# those hostile.cmake does not already assert with their estimate; PHM_MEMORY_LIMIT lowers the
# memory phm believes it has, so the memory estimates are reached with the small inputs of a test.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

function(refused name pattern)
  string(TIMESTAMP t0 "%s%f")
  phm_run(${ARGN})
  string(TIMESTAMP t1 "%s%f")
  math(EXPR ms "(${t1} - ${t0}) / 1000")
  phm_check_error("${name}" "${pattern}")
  if(ms GREATER 1000)
    message(FATAL_ERROR "${name}: the refusal took ${ms} ms")
  endif()
  if(EXISTS "${dir}/u.csv" OR EXISTS "${dir}/u.json")
    message(FATAL_ERROR "${name}: a refused run left an output")
  endif()
  message(STATUS "${name}: refused in ${ms} ms: ${err}")
endfunction()

phm_ok(sim simulate --mode M0 --duration 3 --quiet --out sim.csv)
phm_ok(features features --in sim.csv --column alpha --quiet --out f.csv)

# LSTM weights: the tensors the config declares against those the file holds.
file(WRITE "${dir}/layers.json" "{\"format\": \"phm.lstm\", \"version\": 1, \"config\": {\"input_size\": 1, \"hidden_size\": 1, \"num_layers\": 10000000, \"output_activation\": \"sigmoid\"}, \"state_dict\": {}}")
refused(lstm_layers "layers.json: .*config.num_layers = 10000000 needs 40000000 tensors but \"state_dict\" has 0"
        lstm predict --weights layers.json --in f.csv --out u.csv)
# Declared sizes of binary inputs: an HDF5 dataset of 10^6 x 10^6 doubles in a 1,400-byte file.
refused(hdf5_shape "huge_shape.h5: dataset '/x' would need 16.0 TB but this machine has"
        features --in "${DATA}/io/huge_shape.h5" --column x --fs 1000 --out u.csv)
# A .mat name length of 3.9 GB (a fuzz_mat finding).
refused(mat_name "mat_name_length.mat: corrupt .mat file: the subelement at byte 168 declares 3863805964 bytes"
        features --in "${DATA}/io/mat_name_length.mat" --column X097_DE_time --fs 1000 --out u.csv)

set(ENV{PHM_MEMORY_LIMIT} 100000)
# The scalogram: samples x scales x bytes per coefficient and its text.
refused(cwt_scalogram "the scalogram of [0-9]+ samples x [0-9]+ scales would need [0-9.]+ MB but this machine has 100 kB; use --frames"
        cwt --in sim.csv --column alpha --quiet --out u.csv)
# --select-bic: the largest mixture's responsibilities and covariances.
set(ENV{PHM_MEMORY_LIMIT} 100)
refused(select_bic_memory "a 2-component mixture of [0-9]+ rows would need [0-9.]+ (bytes|kB) but this machine has 100 bytes; use a smaller --select-bic range"
        gmm fit --in f.csv --select-bic 1..2 --force --quiet --out u.json)
unset(ENV{PHM_MEMORY_LIMIT})
no_temporaries(limits)
