# Shared by the CLI test scripts: a fresh work folder, running the tool in it, and the error
# contract (docs/error_handling.md). Each script adds its own checks of what a failure leaves.
set(dir "${WORK}")
file(REMOVE_RECURSE "${dir}")
file(MAKE_DIRECTORY "${dir}")

# `phm ARGN` in the work folder; rc, out and err are set in the caller's scope.
function(phm_run)
  execute_process(COMMAND "${PHM}" ${ARGN} WORKING_DIRECTORY "${dir}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

# A run that must succeed; its out and err are passed to the caller.
function(phm_ok name)
  phm_run(${ARGN})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: `phm ${ARGN}` failed (${rc}): ${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

# The error contract on the caller's rc and err: exit status `PHM_STATUS` (1 = bad data, the
# default; set it to 2 around a usage error) and exactly one line "phm: error: ..." that matches
# `pattern`; with PHM_PROGRESS set (a run without --quiet), progress lines "[stage] ..." may come
# before that line.
function(phm_check_error name pattern)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: the run succeeded but should fail")
  endif()
  if(NOT DEFINED PHM_STATUS)
    set(PHM_STATUS 1)
  endif()
  if(NOT rc EQUAL PHM_STATUS)
    message(FATAL_ERROR "${name}: exit status ${rc}, expected ${PHM_STATUS}: ${err}")
  endif()
  set(progress "")
  if(PHM_PROGRESS)
    set(progress "(\\[[^\n]*\\] [^\n]*\n)*")
  endif()
  if(NOT err MATCHES "^${progress}phm: error: [^\n]*\n$")
    message(FATAL_ERROR "${name}: expected ${progress}one line 'phm: error: ...' on stderr, got: ${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: the message does not say '${pattern}': ${err}")
  endif()
endfunction()

# No staged output (`<target>.phm-tmp-*`, file or folder) left anywhere in the work folder.
function(no_temporaries name)
  file(GLOB_RECURSE left "${dir}/*.phm-tmp-*")
  file(GLOB left_dirs "${dir}/*.phm-tmp-*" "${dir}/*/*.phm-tmp-*")
  if(left OR left_dirs)
    message(FATAL_ERROR "${name}: temporaries left: ${left} ${left_dirs}")
  endif()
endfunction()

# A run that must fail by the contract above and leave no `file` behind (nothing half-written).
function(phm_fails name pattern file)
  phm_run(${ARGN})
  phm_check_error("${name}" "${pattern}")
  if(EXISTS "${dir}/${file}")
    message(FATAL_ERROR "${name}: a failed run left ${file}")
  endif()
endfunction()
