cmake_minimum_required(VERSION 3.22)  # script mode: modern policies (quoted arguments are not variables)
# `phm sweep` as a user meets it: 1 vs 2 threads vs 2 MPI ranks byte-identical, resume after a
# lost point, a failing point reported with its index and reason, bad designs as one line.
# Inputs: PHM, WORK, DATA, MPIEXEC (empty when MPI is not built in).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

function(same name a b)
  file(READ "${dir}/${a}" ta)
  file(READ "${dir}/${b}" tb)
  if(NOT ta STREQUAL tb)
    message(FATAL_ERROR "${name}: ${a} and ${b} differ")
  endif()
endfunction()

set(tiny "${DATA}/sweep/tiny.json")
phm_ok(version --version)
if(NOT out MATCHES "\nMPI: (built in|not built in)")
  message(FATAL_ERROR "phm --version does not say whether MPI is built in: ${out}")
endif()

phm_ok(threads1 sweep --config "${tiny}" --out t1 --threads 1)
if(NOT err MATCHES "\\[sweep\\] 6/6 points" OR NOT err MATCHES "6 points \\(0 resumed, 6 run, 0 failed\\)")
  message(FATAL_ERROR "phm sweep progress/summary: ${err}")
endif()
file(STRINGS "${dir}/t1/results.csv" rows)
list(LENGTH rows n)
list(GET rows 0 header)
if(NOT n EQUAL 7 OR NOT header MATCHES "^index,drivetrain.stiffness,scenario.alpha_noise,claim1,")
  message(FATAL_ERROR "results.csv: ${n} lines, header ${header}")
endif()
phm_ok(threads2 sweep --config "${tiny}" --out t2 --threads 2 --quiet)
same(threads t1/results.csv t2/results.csv)
same(threads_design t1/design.json t2/design.json)

# resume: a lost checkpoint is the only point that runs again
file(REMOVE "${dir}/t2/points/000004.json" "${dir}/t2/results.csv")
phm_ok(resume sweep --config "${tiny}" --out t2 --threads 2)
if(NOT err MATCHES "\\(5 resumed, 1 run, 0 failed\\)")
  message(FATAL_ERROR "resume: ${err}")
endif()
same(resume t1/results.csv t2/results.csv)

if(MPIEXEC)
  # (LeakSanitizer would report Open MPI's own allocations in the sanitizer build.)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env ASAN_OPTIONS=detect_leaks=0
                          "${MPIEXEC}" --allow-run-as-root --oversubscribe -np 2 "${PHM}" sweep --config "${tiny}" --out m2
                  WORKING_DIRECTORY "${dir}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np 2 phm sweep failed (${rc}): ${err}")
  endif()
  same(mpi t1/results.csv m2/results.csv)
  same(mpi_design t1/design.json m2/design.json)
  file(READ "${dir}/m2/times.csv" times)
  if(NOT times MATCHES "\n[0-9]+,1,")
    message(FATAL_ERROR "mpirun -np 2: rank 1 computed no point: ${times}")
  endif()
else()
  message(STATUS "mpirun vs one rank: skipped, this phm is built without MPI")
endif()

# a failing point: its index and reason in one line, the finished points kept
file(WRITE "${dir}/bad_point.json" [[{"format": "phm.sweep",
  "base": {"scenario": {"duration": 2, "transient": 0.5}, "lstm": {"enabled": false}, "gmm": {"k_max": 2, "restarts": 1}},
  "grid": {"drivetrain.stiffness": [50, -3, 70]}}]])
phm_run(sweep --config bad_point.json --out bad --threads 2 --quiet)
phm_check_error(failing_point "sweep: point 1 failed: .*drivetrain.stiffness.*1 of 3 points failed" "${rc}")
if(NOT EXISTS "${dir}/bad/points/000000.json" OR NOT EXISTS "${dir}/bad/points/000002.json")
  message(FATAL_ERROR "failing point: the finished points were not kept")
endif()
file(READ "${dir}/bad/results.csv" bad)
if(NOT bad MATCHES "\n1,-3,[^\n]*,failed,")
  message(FATAL_ERROR "failing point: results.csv does not list it: ${bad}")
endif()

# bad designs: one line naming the key, no folder
file(WRITE "${dir}/typo.json" [[{"format": "phm.sweep", "grid": {"drivetrain.stifness": [1, 2]}}]])
phm_run(sweep --config typo.json --out typo)
phm_check_error(typo "typo.json: grid.drivetrain.stifness: no such key in the phm.pipeline document")
if(EXISTS "${dir}/typo")
  message(FATAL_ERROR "a refused design created its folder")
endif()
phm_run(sweep --config "${tiny}" --out t1 --threads 1)  # t1 exists: same design resumes (nothing to run)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rerun of a finished sweep failed: ${err}")
endif()
phm_run(sweep --config bad_point.json --out t1)
phm_check_error(other_design "holds another sweep's design")
