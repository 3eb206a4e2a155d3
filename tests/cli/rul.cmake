cmake_minimum_required(VERSION 3.22)  # script mode
# `phm rul` as documented: the fit/predict round trip on snapshot folders (real FEMTO fixtures)
# and on a long table, and bad input answered by one `phm: error:` line naming the file, unit or
# row, a non-zero exit and no output file.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")
set(femto "${DATA}/fleet/femto")
set(table "${DATA}/fleet/fleet_table.csv")

function(check_rul_csv path expected_rows)
  file(STRINGS "${dir}/${path}" lines)
  list(LENGTH lines n)
  math(EXPR want "${expected_rows} + 1")
  if(NOT n EQUAL want)
    message(FATAL_ERROR "${path}: ${n} lines, expected ${want}")
  endif()
  list(GET lines 0 header)
  if(NOT header MATCHES "^unit,time,rul,rul_lower,rul_upper,status")
    message(FATAL_ERROR "${path} header: ${header}")
  endif()
endfunction()

# help lists the subcommand
phm_ok(help --help)
execute_process(COMMAND "${PHM}" --help OUTPUT_VARIABLE help)
if(NOT help MATCHES "rul")
  message(FATAL_ERROR "phm --help does not list rul")
endif()

# --- snapshot folders: the contract exactly as written (--quiet added only on the second run) ---
set(units ${femto}/Bearing1_1 ${femto}/Bearing2_1 ${femto}/Bearing3_1)
phm_ok(fit_snapshots rul fit --units ${units} --pattern acc_*.csv --columns 5,6 --fs 25600 --interval 10 --out model.json)
if(NOT err MATCHES "snapshots")
  message(FATAL_ERROR "phm rul fit: no progress on stderr: ${err}")
endif()
file(READ "${dir}/model.json" model)
foreach(key "\"format\": \"phm.rul.cli\"" "\"kind\": \"snapshots\"" "c5_peak" "\"estimator\"")
  string(FIND "${model}" "${key}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "model.json lacks ${key}")
  endif()
endforeach()
phm_ok(predict_snapshots rul predict --model model.json --units ${units} --pattern acc_*.csv --columns 5,6 --fs 25600
       --interval 10 --out rul.csv --quiet)
if(NOT err STREQUAL "")
  message(FATAL_ERROR "--quiet still printed: ${err}")
endif()
check_rul_csv(rul.csv 3)
file(STRINGS "${dir}/rul.csv" lines)
list(GET lines 1 first)
if(NOT first MATCHES "^Bearing1_1,150,")
  message(FATAL_ERROR "rul.csv first row: ${first}")
endif()
phm_ok(predict_all rul predict --model model.json --units ${femto}/Bearing2_1 --pattern acc_*.csv --columns 5,6
       --fs 25600 --interval 10 --all-times --level 0.8 --out all.csv --quiet)
check_rul_csv(all.csv 12)

# --- long table ---
phm_ok(fit_table rul fit --in ${table} --unit-column unit --time-column cycle --out tmodel.json --quiet)
file(READ "${dir}/tmodel.json" tmodel)
string(FIND "${tmodel}" "temperature" at)
if(at EQUAL -1)
  message(FATAL_ERROR "tmodel.json: without --columns every numeric column is a candidate feature")
endif()
phm_ok(predict_table rul predict --model tmodel.json --in ${table} --unit-column unit --time-column cycle --out trul.csv --quiet)
check_rul_csv(trul.csv 4)
phm_ok(fit_table_cols rul fit --in ${table} --unit-column unit --time-column cycle --columns wear,temperature
       --model linear --out cmodel.json --quiet)
# the stacked ensemble with K-fold random-cut evaluation and log-calibrated intervals, round trip
phm_ok(fit_ensemble rul fit --in ${table} --unit-column unit --time-column cycle --model ensemble --loo-folds 2
       --loo-random-cuts 3 --selection-metric rmse --calibration log --samples 200 --out emodel.json)
if(NOT err MATCHES "weight" OR NOT err MATCHES "calibrated intervals")
  message(FATAL_ERROR "phm rul fit --model ensemble: no weights or calibration on stderr: ${err}")
endif()
file(READ "${dir}/emodel.json" emodel)
foreach(key "\"kind\": \"ensemble\"" "\"members\"" "\"calibration\"" "\"weights\"")
  string(FIND "${emodel}" "${key}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "emodel.json lacks ${key}")
  endif()
endforeach()
phm_ok(predict_ensemble rul predict --model emodel.json --in ${table} --unit-column unit --time-column cycle
       --out erul.csv --quiet)
check_rul_csv(erul.csv 4)
phm_fails(bad_calibration "unknown calibration 'wide'" bad.json rul fit --in ${table} --unit-column unit
          --time-column cycle --calibration wide --out bad.json --quiet)
phm_fails(bad_folds "loo_folds" bad.json rul fit --in ${table} --unit-column unit --time-column cycle --loo-folds 1
          --out bad.json --quiet)

# --- bad input: one line, the culprit named, no output file ---
file(MAKE_DIRECTORY "${dir}/empty")
phm_fails(empty_folder "empty.*is empty" out.json rul fit --units ${dir}/empty --columns 5,6 --out out.json --quiet)
phm_fails(no_match "no file in .*matches 'vib_" out.json rul fit --units ${units} --pattern vib_*.csv --out out.json --quiet)
file(MAKE_DIRECTORY "${dir}/single")
file(COPY "${femto}/Bearing1_1/acc_1.csv" DESTINATION "${dir}/single")
phm_fails(single "single.*single snapshot" out.json rul fit --units ${dir}/single --out out.json --quiet)
phm_fails(out_of_range "acc_1.csv.*column index 9 out of range" out.json rul fit --units ${units} --columns 5,9 --out out.json --quiet)
file(COPY "${femto}/Bearing2_1" DESTINATION "${dir}/nan")
file(APPEND "${dir}/nan/Bearing2_1/acc_5.csv" "9,39,39,65664,0.1,nan\n")
phm_fails(nan_snapshot "acc_5.csv' line 129 column 6" out.json rul fit --units ${units} ${dir}/nan/Bearing2_1 --out out.json --quiet)
file(COPY "${femto}/Bearing3_1" DESTINATION "${dir}/ragged")
file(WRITE "${dir}/ragged/Bearing3_1/acc_7.csv" "9,39,39,65664,0.1\n9,39,39,65665,0.2\n")
phm_fails(channels "acc_7.csv' has 5 columns" out.json rul fit --units ${dir}/ragged/Bearing3_1 --columns 4,5 --out out.json --quiet)

file(WRITE "${dir}/bad_time.csv" "unit,cycle,wear\nA,1,0.1\nA,2,0.2\nA,2,0.3\nB,1,0.1\nB,2,0.4\n")
phm_fails(time_order "bad_time.csv line 4: unit 'A': time 2 does not increase" out.json
          rul fit --in bad_time.csv --unit-column unit --time-column cycle --out out.json --quiet)
file(WRITE "${dir}/bad_nan.csv" "unit,cycle,wear\nA,1,0.1\nA,2,nan\nB,1,0.1\nB,2,0.4\n")
phm_fails(table_nan "bad_nan.csv line 3: unit 'A': column 'wear' is not finite" out.json
          rul fit --in bad_nan.csv --unit-column unit --time-column cycle --out out.json --quiet)
file(WRITE "${dir}/one_row.csv" "unit,cycle,wear\nA,1,0.1\nA,2,0.3\nB,1,0.1\n")
phm_fails(one_row "one_row.csv line 4: unit 'B' has a single row" out.json
          rul fit --in one_row.csv --unit-column unit --time-column cycle --out out.json --quiet)
file(WRITE "${dir}/missing.csv" "unit,cycle,wear,noise\nA,1,0.1,1\nA,2,0.3,2\n")
phm_fails(missing_feature "missing.csv has no feature 'temperature' that the model needs" out.csv
          rul predict --model tmodel.json --in missing.csv --unit-column unit --time-column cycle --out out.csv --quiet)
phm_fails(missing_channel "no feature 'c6_mean' that the model needs" out.csv
          rul predict --model model.json --units ${units} --columns 5,4 --out out.csv --quiet)
phm_fails(fs_mismatch "--fs 12800 differs from the model's 25600" out.csv
          rul predict --model model.json --units ${units} --fs 12800 --out out.csv --quiet)
phm_fails(kind_mismatch "fitted on snapshots input" out.csv
          rul predict --model model.json --in ${table} --unit-column unit --time-column cycle --out out.csv --quiet)
phm_fails(bad_limit "--limit must look like FEATURE=VALUE" out.json rul fit --units ${units} --limit 20 --out out.json --quiet)
phm_fails(no_input "give --units DIR... or --in FILE" out.json rul fit --out out.json --quiet)
