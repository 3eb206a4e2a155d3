cmake_minimum_required(VERSION 3.22)  # script mode: modern policies (quoted arguments are not variables)
# The `phm` tool as a user meets it: --help and --version, one pipeline through every
# subcommand, and bad input answered by one line on stderr, a non-zero exit and no output file.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

# bad input: exit status != 0, exactly one line "phm: error: ..." (matching `pattern`), `file` not created
function(phm_fails name pattern file)
  phm_run(${ARGN})
  phm_check_error("${name}" "${pattern}")
  file(GLOB leftovers "${dir}/${file}*")
  if(leftovers)
    message(FATAL_ERROR "${name}: a failed run left ${leftovers}")
  endif()
endfunction()

function(first_line path var)
  file(STRINGS "${dir}/${path}" lines LIMIT_COUNT 1)
  set(${var} "${lines}" PARENT_SCOPE)
endfunction()

phm_ok(help --help)
foreach(cmd simulate features gmm cwt lstm reproduce)
  if(NOT out MATCHES "${cmd}")
    message(FATAL_ERROR "phm --help does not list '${cmd}': ${out}")
  endif()
endforeach()
phm_ok(version --version)
if(NOT out MATCHES "^phm [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "phm --version printed: ${out}")
endif()

# One short pipeline through the subcommands.
phm_ok(simulate simulate --mode M9 --duration 3 --transient 1 --seed 7 --quiet --out sim.csv)
first_line(sim.csv header)
if(NOT header MATCHES "^t,phi,omega,alpha")
  message(FATAL_ERROR "phm simulate header: ${header}")
endif()
phm_ok(simulate_exact simulate --mode M0 --duration 3 --noise 0 --quiet --out exact.csv)
phm_ok(features features --in sim.csv --column alpha --window 100 --hop 100 --quiet --out features.csv)
first_line(features.csv header)
if(NOT header MATCHES "mean,rms,std,var,peak_to_peak,max,min,crest_factor")
  message(FATAL_ERROR "phm features header: ${header}")
endif()
file(STRINGS "${dir}/features.csv" rows)
list(LENGTH rows n_rows)
if(NOT n_rows EQUAL 21)  # header + 2 s / 0.1 s windows
  message(FATAL_ERROR "phm features wrote ${n_rows} lines, expected 21")
endif()
# 20 windows cannot support 89 free parameters (K = 2 full on 8 features): refused, or --force.
phm_fails(too_many_parameters "89 free parameters but only 20 samples" bad_model.json
          gmm fit --in features.csv --components 2 --seed 42 --quiet --out bad_model.json)
phm_ok(gmm_fit gmm fit --in features.csv --components 2 --seed 42 --force --quiet --out model.json)
phm_ok(gmm_score gmm score --model model.json --in features.csv --quiet --out nll.csv)
file(STRINGS "${dir}/nll.csv" nll)
list(LENGTH nll n_nll)
list(GET nll 0 nll_header)
if(NOT nll_header MATCHES "^window_start,t,nll$" OR NOT n_nll EQUAL 21)
  message(FATAL_ERROR "phm gmm score: header '${nll_header}', ${n_nll} lines")
endif()
phm_ok(cwt cwt --in sim.csv --column alpha --fs 1000 --voices 4 --fmin 5 --fmax 100 --quiet --out scalogram.csv)

# LSTM: 12 sequences of 3 frames of 2 features (target = mean of the first feature), train, predict.
set(seq "sequence,target,group,step,f1,f2\n")
foreach(n RANGE 0 11)
  math(EXPR g "${n} / 6")
  foreach(k RANGE 0 2)
    math(EXPR a "(${n} * 7 + ${k} * 3) % 10")
    math(EXPR b "(${n} * 3 + ${k}) % 5")
    string(APPEND seq "${n},0.${n},${g},${k},0.${a},0.${b}\n")
  endforeach()
endforeach()
file(WRITE "${dir}/sequences.csv" "${seq}")
phm_ok(lstm_train lstm train --in sequences.csv --hidden 4 --epochs 3 --batch 4 --quiet --out weights.json --history history.csv)
phm_ok(lstm_predict lstm predict --weights weights.json --in sequences.csv --quiet --out predictions.csv)
file(STRINGS "${dir}/predictions.csv" pred)
list(LENGTH pred n_pred)
list(GET pred 0 pred_header)
if(NOT n_pred EQUAL 13 OR NOT pred_header MATCHES "predicted")
  message(FATAL_ERROR "phm lstm predict: header '${pred_header}', ${n_pred} lines (expected 13)")
endif()
file(READ "${dir}/weights.json" weights)
foreach(key weight_ih_l0 weight_hh_l0 bias_ih_l0 bias_hh_l0)
  if(NOT weights MATCHES "${key}")
    message(FATAL_ERROR "weights.json lacks the PyTorch state_dict name ${key}")
  endif()
endforeach()
file(WRITE "${dir}/wide.csv" "sequence,target,f1,f2,f3\n0,0.5,1,2,3\n")
phm_fails(lstm_feature_mismatch "feature|input" bad_pred.csv lstm predict --weights weights.json --in wide.csv --quiet --out bad_pred.csv)

# Recordings in other formats (tests/data/io, written by NumPy, SciPy and h5py).
set(io_data "${CMAKE_CURRENT_LIST_DIR}/../data/io")
phm_ok(features_mat features --in ${io_data}/cwru_like.mat --column _DE_time --fs 12000 --window 16 --hop 16
       --quiet --out mat_features.npy)
phm_ok(features_h5 features --in ${io_data}/recording.h5 --column /bearing1/acc:2 --window 16 --hop 16
       --quiet --out h5_features.csv)
phm_ok(gmm_fit_npy gmm fit --in mat_features.npy --columns rms --components 1 --quiet --out npy_model.json)
phm_ok(gmm_score_npy gmm score --model npy_model.json --in mat_features.npy --quiet --out npy_nll.csv)
first_line(npy_nll.csv npy_nll_header)
if(NOT npy_nll_header STREQUAL "window_start,nll")
  message(FATAL_ERROR "phm gmm score on .npy: header '${npy_nll_header}'")
endif()
phm_ok(features_bands features --in ${io_data}/stereo_i16.wav --column 2 --window 32 --hop 32 --extended
       --bands 0,1000,4000 --quiet --out wav_bands.csv)
first_line(wav_bands.csv bands_header)
if(NOT bands_header MATCHES "spectral_centroid,band_power_0_1000_hz,band_power_1000_4000_hz$")
  message(FATAL_ERROR "phm features --bands header: ${bands_header}")
endif()
phm_fails(bands_not_increasing "band" bad_bands.csv features --in ${io_data}/stereo_i16.wav --column 1 --window 32
          --extended --bands 0,4000,1000 --quiet --out bad_bands.csv)
phm_fails(no_rate "sampling rate is unknown: give --fs" bad_rate.csv
          features --in ${io_data}/cwru_like.mat --column _DE_time --window 16 --quiet --out bad_rate.csv)
file(WRITE "${dir}/gap.csv" "t,x\n0,1\n0.001,2\n0.002,3\n0.5,4\n0.501,5\n")
phm_fails(time_gap "from data row 3 to row 4" bad_gap.csv features --in gap.csv --column x --window 2 --quiet --out bad_gap.csv)
file(MAKE_DIRECTORY "${dir}/a_folder")
phm_fails(folder_input "Is a directory" bad_folder.csv cwt --in a_folder --fs 100 --quiet --out bad_folder.csv)
phm_fails(corrupt_mat "not a MATLAB .mat file" bad_mat.csv
          features --in ${io_data}/not_a_mat.mat --column x --fs 1 --quiet --out bad_mat.csv)
phm_fails(missing_variable "no variable named '_BA_time'" bad_var.csv
          features --in ${io_data}/cwru_like.mat --column _BA_time --fs 1 --quiet --out bad_var.csv)
phm_fails(truncated_npy "truncated" bad_npy.csv gmm score --model model.json --in ${io_data}/truncated.npy --quiet --out bad_npy.csv)
foreach(bad "1..2x" "3..1" "1,3" "-1..4")
  phm_fails(select_bic_${bad} "--select-bic" bad_select.json
            gmm fit --in features.csv --select-bic ${bad} --force --quiet --out bad_select.json)
endforeach()
phm_ok(select_bic_dash gmm fit --in features.csv --columns rms --select-bic 1-2 --quiet --out sel_dash.json)
phm_ok(select_bic_list gmm fit --in features.csv --columns rms --select-bic 1,2 --quiet --out sel_list.json)
file(READ "${dir}/sel_dash.json" sel_dash)
file(READ "${dir}/sel_list.json" sel_list)
if(NOT sel_dash STREQUAL sel_list OR NOT sel_dash MATCHES "\"n_components\": 2")
  message(FATAL_ERROR "--select-bic 1-2 and 1,2 differ or do not scan K = 2")
endif()
file(WRITE "${dir}/labelled.csv" "mode,x\nM0,1\nM0,2\nM1,3\nM1,5\n")
phm_fails(unknown_healthy "labels present: M0, M1" bad_healthy.json
          gmm fit --in labelled.csv --columns x --label-column mode --healthy M7 --quiet --out bad_healthy.json)

# Bad input.
phm_fails(signal_flag_alone "--healthy: only applies with --signal" out_alone reproduce --healthy ok --quiet --out out_alone)
phm_fails(unknown_mode "M42" bad_sim.csv simulate --mode M42 --quiet --out bad_sim.csv)
phm_fails(missing_column "no column named 'alpa'" bad_features.csv
          features --in sim.csv --column alpa --quiet --out bad_features.csv)
phm_fails(zero_hop "hop" bad_features.csv features --in sim.csv --column alpha --hop 0 --quiet --out bad_features.csv)
phm_fails(window_too_long "window" bad_features.csv
          features --in sim.csv --column alpha --window 100000 --quiet --out bad_features.csv)
phm_fails(fmax_above_nyquist "Nyquist|fs/2|fmax" bad_cwt.csv
          cwt --in sim.csv --column alpha --fs 1000 --fmax 600 --quiet --out bad_cwt.csv)
file(WRITE "${dir}/broken.json" "{ \"weights\": [1, 2")
phm_fails(malformed_model "JSON" bad_nll.csv gmm score --model broken.json --in features.csv --quiet --out bad_nll.csv)
file(WRITE "${dir}/nan.csv" "t,alpha\n0,1\n0.001,nan\n0.002,3\n")
phm_fails(nan_signal "finite|NaN|nan" bad_nan.csv features --in nan.csv --column alpha --window 2 --hop 1 --quiet --out bad_nan.csv)
