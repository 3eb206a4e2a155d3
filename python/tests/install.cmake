# `cmake --install` of the Python component into a fresh prefix, then `import phm` from there
# with nothing of the build tree on the path (the layout docs/python.md promises).
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${PHM_BUILD_DIR}" --prefix "${PREFIX}" --component phm_python
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
set(ENV{PYTHONPATH} "${PREFIX}/${SUBDIR}")
execute_process(COMMAND "${PYTHON}" -c
  "import phm, numpy as np; import os; assert phm.__file__.startswith(os.environ['PYTHONPATH']), phm.__file__; m = phm.gmm.GaussianMixture(2, random_state=0).fit(np.random.default_rng(0).normal(size=(50, 2))); print(phm.__version__, m.n_iter_)"
  WORKING_DIRECTORY "${PREFIX}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import phm from ${PREFIX}/${SUBDIR} failed:\n${out}\n${err}")
endif()
message(STATUS "installed phm imports: ${out}")
