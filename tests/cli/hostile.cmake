cmake_minimum_required(VERSION 3.22)
# Hostile input and faults (docs/error_handling.md): every failure is one line `phm: error:`,
# exit 2 for usage errors, leaves earlier outputs byte-identical, writes nothing outside the
# folder asked for; symlinks are written through, devices written directly, modes kept.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

# fails(name status pattern args...): exit `status`, one line "phm: error: ..." matching `pattern`,
# no run of 30 digits, and fast: the run gets a CPU-time limit of 10 s (RLIMIT_CPU, `ulimit -t`;
# a refusal takes milliseconds, the work it refuses minutes or hours). CPU time, unlike the wall
# clock, does not grow with the machine's load; a run killed by the limit (SIGXCPU) has no
# `phm: error:` line and fails the checks below.
function(fails name status pattern)
  execute_process(COMMAND sh -c "ulimit -t 10 && exec \"$0\" \"$@\"" "${PHM}" ${ARGN} WORKING_DIRECTORY "${dir}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL status)
    message(FATAL_ERROR "${name}: `phm ${ARGN}` exited ${rc}, expected ${status}: ${err}")
  endif()
  set(PHM_STATUS ${status})
  phm_check_error("${name}" "${pattern}")
  if(err MATCHES "[0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9][0-9]")
    message(FATAL_ERROR "${name}: the message prints a huge number: ${err}")
  endif()
endfunction()

function(expect_content name path expected)
  file(READ "${dir}/${path}" got)
  if(NOT got STREQUAL expected)
    message(FATAL_ERROR "${name}: ${path} changed: '${got}'")
  endif()
endfunction()

phm_ok(sim simulate --mode M0 --duration 3 --quiet --out sim.csv)
phm_ok(features features --in sim.csv --column alpha --quiet --out f.csv)
phm_ok(gmm_fit gmm fit --in f.csv --components 1 --force --quiet --out m.json)

# ---- #1 deep JSON: refused before parsing, no crash --------------------------------------
string(REPEAT "[" 100000 open)
string(REPEAT "]" 100000 close)
file(WRITE "${dir}/deep.json" "${open}${close}")
fails(deep_modes 1 "deep.json: JSON nested deeper than 256" simulate --modes deep.json --all --out deep.csv)
string(REPEAT "[" 5000 open)
string(REPEAT "]" 5000 close)
file(WRITE "${dir}/deep_cfg.json" "{\"format\": \"phm.pipeline\", \"version\": 1, \"health\": {\"k_sigma\": ${open}1${close}}}")
fails(deep_config 1 "deep_cfg.json: JSON nested deeper than 256 levels at line 1, column [0-9]+ \\(key 'health.k_sigma" reproduce --config deep_cfg.json --out deep_out)
# ---- #13 messages name the file and the key ------------------------------------------------
file(READ "${dir}/m.json" model)
string(JSON bad_columns SET "${model}" columns "[1, 2]")
file(WRITE "${dir}/m_columns.json" "${bad_columns}")
fails(model_columns_type 1 "m_columns.json: .*string" gmm score --model m_columns.json --in f.csv --out n.csv)
if(err MATCHES "json.exception")
  message(FATAL_ERROR "model_columns_type: raw nlohmann message: ${err}")
endif()
file(WRITE "${dir}/huge.json" "{\"format\": \"phm.gmm\", \"version\": 1, \"weights_\": [1e400]}")
fails(number_out_of_range 1 "huge.json: number 1e400 at line 1, column [0-9]+ \\(key 'weights_\\[0\\]'\\) is outside the range"
      gmm score --model huge.json --in f.csv --out n.csv)
# every reader names the file and the key of a value of the wrong type (here the RUL model)
set(fleet "${CMAKE_CURRENT_LIST_DIR}/../data/fleet/fleet_table.csv")
phm_ok(rul_fit rul fit --in "${fleet}" --time-column cycle --model linear --samples 200 --quiet --out rul.json)
file(READ "${dir}/rul.json" rul_model)
string(JSON rul_bad SET "${rul_model}" estimator options seed "\"x\"")
file(WRITE "${dir}/rul_seed.json" "${rul_bad}")
fails(rul_seed_type 1 "rul_seed.json: .*\"seed\" must be a non-negative integer, got string"
      rul predict --model rul_seed.json --in "${fleet}" --time-column cycle --quiet --out p.csv)
string(JSON rul_bad SET "${rul_model}" estimator feature_names 0 "7")
file(WRITE "${dir}/rul_names.json" "${rul_bad}")
fails(rul_names_type 1 "rul_names.json: .*\"feature_names\"\\[0\\] must be a string, got number"
      rul predict --model rul_names.json --in "${fleet}" --time-column cycle --quiet --out p.csv)
string(JSON rul_bad SET "${rul_model}" estimator options samples "1e15")
file(WRITE "${dir}/rul_samples.json" "${rul_bad}")
fails(rul_samples_limit 1 "rul_samples.json: .*\"samples\" must be an integer in \\[10, 10000000\\]"
      rul predict --model rul_samples.json --in "${fleet}" --time-column cycle --quiet --out p.csv)
# ---- #14 version without truncation ----------------------------------------------------------
string(JSON v_big SET "${model}" version "4294967297")
file(WRITE "${dir}/m_version.json" "${v_big}")
fails(version_truncation 1 "unsupported version 4294967297" gmm score --model m_version.json --in f.csv --out n.csv)

# ---- #2 reproduce --out never replaces a user's folder or file --------------------------------
file(WRITE "${dir}/data/rec.csv" "x\n")
fails(reproduce_user_folder 1 "not made by phm" reproduce --out data --quiet)
expect_content(reproduce_user_folder data/rec.csv "x\n")
file(WRITE "${dir}/plain.txt" "keep\n")
fails(reproduce_over_file 1 "not a folder" reproduce --out plain.txt --quiet)
expect_content(reproduce_over_file plain.txt "keep\n")

# ---- #3 symlink written through, /dev/null stays a device, modes kept, "-" = stdout ----------
file(WRITE "${dir}/real.csv" "old\n")
file(CREATE_LINK real.csv "${dir}/link.csv" SYMBOLIC)
phm_ok(symlink features --in sim.csv --column alpha --quiet --out link.csv)
if(NOT IS_SYMLINK "${dir}/link.csv")
  message(FATAL_ERROR "symlink: link.csv was replaced by a file")
endif()
file(STRINGS "${dir}/real.csv" real LIMIT_COUNT 1)
if(NOT real MATCHES "window_start")
  message(FATAL_ERROR "symlink: the link target was not written: ${real}")
endif()
if(EXISTS /dev/null)
  phm_ok(dev_null features --in sim.csv --column alpha --quiet --out /dev/null)
  execute_process(COMMAND test -c /dev/null RESULT_VARIABLE is_char)
  if(is_char)
    message(FATAL_ERROR "dev_null: /dev/null is no longer a character device")
  endif()
endif()
file(WRITE "${dir}/private.csv" "old\n")
file(CHMOD "${dir}/private.csv" PERMISSIONS OWNER_READ OWNER_WRITE)
phm_ok(permissions features --in sim.csv --column alpha --quiet --out private.csv)
execute_process(COMMAND stat -c %a "${dir}/private.csv" OUTPUT_VARIABLE mode OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT mode STREQUAL "600")
  message(FATAL_ERROR "permissions: private.csv became ${mode}")
endif()
phm_ok(stdout gmm score --model m.json --in f.csv --quiet --out -)
if(NOT out MATCHES "^window_start,t,nll\n")
  message(FATAL_ERROR "stdout: --out - printed: ${out}")
endif()

# ---- #4 names from data never escape the folder -------------------------------------------------
file(WRITE "${dir}/escape.json" "[{\"name\": \"../escaped\", \"healthy\": true, \"bearing_tau\": 0.03, \"disturbance\": {\"kind\": \"none\"}}]")
phm_ok(path_escape simulate --modes escape.json --all --duration 2 --quiet --out-dir out/inner)
if(EXISTS "${dir}/out/escaped.csv" OR EXISTS "${dir}/escaped.csv")
  message(FATAL_ERROR "path_escape: a file was written outside out/inner")
endif()
if(NOT EXISTS "${dir}/out/inner/_._escaped.csv")
  file(GLOB inner "${dir}/out/inner/*")
  message(FATAL_ERROR "path_escape: expected out/inner/_._escaped.csv, found ${inner}")
endif()

# ---- #5 multi-output commands are all or nothing --------------------------------------------
file(WRITE "${dir}/a.csv" "previous\n")
fails(stats_missing_folder 1 "nodir" simulate --mode M0 --duration 2 --quiet --out a.csv --stats nodir/s.json)
expect_content(stats_missing_folder a.csv "previous\n")
file(MAKE_DIRECTORY "${dir}/d/M1.csv")
file(WRITE "${dir}/d/M0.csv" "previous\n")
fails(out_dir_target_is_folder 1 "is a folder" simulate --all --duration 2 --quiet --out-dir d)
expect_content(out_dir_target_is_folder d/M0.csv "previous\n")
no_temporaries(multi_output)

# an unwritable target (a path whose parent is a regular file: refused for root as well, which
# ignores permission bits) fails before anything is replaced
file(WRITE "${dir}/b.csv" "previous\n")
fails(unwritable_target 1 "plain.txt/s.json.*is not a folder" simulate --mode M0 --duration 2 --quiet --out b.csv --stats plain.txt/s.json)
expect_content(unwritable_target b.csv "previous\n")
no_temporaries(unwritable_target)

# ---- #8 #15 usage errors: one line, exit 2, no clamping ----------------------------------------
fails(window_not_integer 2 "--window" features --in sim.csv --window 1.5 --out u.csv)
fails(epochs_zero 2 "--epochs.*positive" lstm train --in f.csv --epochs 0 --out u.json)
fails(seed_negative 2 "--seed.*non-negative integer" simulate --mode M0 --seed -1 --out u.csv)
fails(seed_2_64 2 "--seed.*at most" simulate --mode M0 --seed 18446744073709551616 --out u.csv)
fails(seed_float 2 "--seed" simulate --mode M0 --seed 1e23 --out u.csv)
fails(patience_negative 2 "--patience" lstm train --in f.csv --patience -1 --out u.json)
fails(sampling_rate_negative 2 "(--fs|--sampling-rate).*positive" features --in sim.csv --sampling-rate -1 --out u.csv)
fails(unknown_option 2 "--bogus" features --in sim.csv --bogus --out u.csv)
fails(select_bic_trailing 1 "--select-bic must be a range" gmm fit --in f.csv --select-bic 1..2x --out u.json)
# ---- #16 no overflow in messages; non-uniform time refused --------------------------------------
fails(skip_seconds_huge 1 "longer than the signal" features --in sim.csv --skip-seconds 1e300 --out u.csv)
file(WRITE "${dir}/jitter.csv" "t,alpha\n0,1\n0.001,2\n0.002,3\n0.0035,4\n0.0045,5\n")
fails(time_not_uniform 1 "not uniformly sampled" features --in jitter.csv --window 2 --hop 2 --out u.csv)
# ---- #17 outputs may not alias inputs ------------------------------------------------------
file(READ "${dir}/m.json" model_before)
fails(output_is_input 1 "also an input" gmm score --model m.json --in f.csv --out f.csv)
expect_content(output_is_input m.json "${model_before}")
# ---- #18 the OS reason -----------------------------------------------------------------------
fails(missing_input 1 "missing.csv.*No such file" features --in missing.csv --out u.csv)

# ---- #12 resource limits: refused at once with the estimate ---------------------------------
file(WRITE "${dir}/layers.json" "{\"format\": \"phm.lstm\", \"version\": 1, \"config\": {\"input_size\": 1, \"hidden_size\": 1, \"num_layers\": 10000000, \"output_activation\": \"sigmoid\"}, \"state_dict\": {}}")
fails(lstm_layers 1 "layers.json: .*num_layers" lstm predict --weights layers.json --in f.csv --out u.csv)
file(WRITE "${dir}/hidden.json" "{\"format\": \"phm.lstm\", \"version\": 1, \"config\": {\"input_size\": 1, \"hidden_size\": 100000, \"num_layers\": 1, \"output_activation\": \"sigmoid\"}, \"state_dict\": {\"a\": [1], \"b\": [1], \"c\": [1], \"lstm.weight_ih_l0\": [[1]]}}")
fails(lstm_hidden 1 "hidden.json: .*weight_ih_l0" lstm predict --weights hidden.json --in f.csv --out u.csv)
file(WRITE "${dir}/seq.csv" "sequence,target,f1\n0,0.5,1\n0,0.5,2\n1,0.2,3\n1,0.2,4\n")
fails(lstm_train_hidden 1 "would need .* but this machine has" lstm train --in seq.csv --hidden 10000000 --out u.json)
fails(cwt_fmin 1 "lowest frequency .* at least" cwt --in sim.csv --column alpha --fmin 1e-5 --quiet --out u.csv)
fails(select_bic_range 1 "up to 1000000 components" gmm fit --in f.csv --select-bic 1..1000000 --out u.json)
fails(simulate_samples 1 "would need .* GB but this machine has" simulate --mode M0 --duration 1000000 --fs 1000 --out u.csv)
no_temporaries(limits)

# ---- #6 interrupts: exit 130, no temporaries. A background job of sh starts with SIGINT ignored
# (and phm keeps a signal ignored on entry), so perl (Debian: perl-base, essential) restores the
# default disposition before it execs phm.
file(WRITE "${dir}/interrupt.sh" [=[
perl -e '$SIG{INT} = q(DEFAULT); exec @ARGV' "$1" reproduce --out int_report --quiet &
pid=$!
sleep 1
kill -INT $pid
wait $pid
echo rc=$?
]=])
execute_process(COMMAND sh interrupt.sh "${PHM}"
                WORKING_DIRECTORY "${dir}" OUTPUT_VARIABLE int_out ERROR_VARIABLE int_err)
if(NOT int_out MATCHES "rc=130")
  message(FATAL_ERROR "sigint: expected exit 130, got ${int_out} ${int_err}")
endif()
if(NOT int_err MATCHES "phm: error: interrupted by SIGINT")
  message(FATAL_ERROR "sigint: stderr: ${int_err}")
endif()
if(EXISTS "${dir}/int_report")
  message(FATAL_ERROR "sigint: an interrupted run left its report folder")
endif()
no_temporaries(sigint)
