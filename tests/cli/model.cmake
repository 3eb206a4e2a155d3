cmake_minimum_required(VERSION 3.22)
# `phm simulate --model`: an MSL example model file to CSV (header = t + the file's outputs, one
# row per sample), and bad model files answered by one error line naming the component and key,
# with no output file left behind.
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

function(model_fails name pattern json)
  file(WRITE "${dir}/${name}.json" "${json}")
  phm_run(simulate --model ${name}.json --out ${name}.csv)
  phm_check_error("${name}" "${pattern}")
  if(EXISTS "${dir}/${name}.csv")
    message(FATAL_ERROR "${name}: a failed run left ${name}.csv")
  endif()
endfunction()

phm_ok(lossy simulate --model "${EXAMPLES}/msl/LossyGearDemo1.json" --out lossy.csv)
file(STRINGS "${dir}/lossy.csv" rows)
list(LENGTH rows n)
list(GET rows 0 header)
if(NOT header STREQUAL "t,Inertia1.w,Inertia2.w,gear.tau_loss,gear.mode" OR NOT n EQUAL 502)  # header + 0..0.5 s at 1 kHz
  message(FATAL_ERROR "simulate --model: header '${header}', ${n} lines")
endif()
phm_ok(short simulate --model "${EXAMPLES}/msl/CoupledClutches.json" --duration 0.1 --fs 100 --out short.csv)
file(STRINGS "${dir}/short.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 12)
  message(FATAL_ERROR "simulate --model --duration 0.1 --fs 100: ${n} lines, expected 12")
endif()

set(head "{\"format\": \"phm.dynamics.model\", \"version\": 1, \"components\": [")
model_fails(negative_inertia "heavy\\.J: must be non-negative"
  "${head}{\"type\": \"Inertia\", \"name\": \"heavy\", \"J\": -1}]}")
model_fails(unknown_type "components\\[0\\]\\.type: unknown component type \"Flywheel\""
  "${head}{\"type\": \"Flywheel\", \"name\": \"f\"}]}")
model_fails(unknown_key "components\\[0\\]\\.mass"
  "${head}{\"type\": \"Inertia\", \"name\": \"shaft\", \"mass\": 1}]}")
model_fails(unconnected "spring\\.flange_b: flange not connected"
  "${head}{\"type\": \"Inertia\", \"name\": \"shaft\"}, {\"type\": \"Spring\", \"name\": \"spring\"}], \"connections\": [[\"shaft.flange_b\", \"spring.flange_a\"]]}")
phm_run(simulate --model "${EXAMPLES}/msl/First.json" --mode M0 --out mixed.csv)
phm_check_error(mixed "--mode does not apply to --model")
