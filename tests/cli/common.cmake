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

# The error contract on the caller's rc and err: a non-zero exit and exactly one line
# "phm: error: ..." that matches `pattern`.
function(phm_check_error name pattern)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: the run succeeded but should fail")
  endif()
  if(NOT err MATCHES "^phm: error: [^\n]*\n$")
    message(FATAL_ERROR "${name}: expected one line 'phm: error: ...' on stderr, got: ${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${name}: the message does not say '${pattern}': ${err}")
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
