cmake_minimum_required(VERSION 3.22)
# Today's tool still writes, byte for byte, the committed outputs that library tests reload:
#   gmm fit --standardize + gmm score  → tests/data/health/gmm_standardize/ (make_gmm_standardize.py),
#     reloaded by tests/health/cli_model_reload_test.cpp (scores equal, and equal to SciPy's);
#   lstm train --standardize + lstm predict → tests/data/lstm/cli_standardize/ (make_cli_standardize.py),
#     checked by tests/lstm/cli_predict_reload_test.cpp (predictions = the model's on features
#     standardized by hand).
include("${CMAKE_CURRENT_LIST_DIR}/common.cmake")

# The files written into the work folder equal those of `fixture`.
function(same_as_fixture name fixture)
  foreach(f IN LISTS ARGN)
    file(SHA256 "${dir}/${f}" got)
    file(SHA256 "${fixture}/${f}" want)
    if(NOT got STREQUAL want)
      message(FATAL_ERROR "${name}: ${f} differs from ${fixture}/${f} (regenerate it only for an intended change, "
                          "with the make_*.py script beside it)")
    endif()
  endforeach()
endfunction()

set(gmm "${DATA}/health/gmm_standardize")
phm_ok(gmm_fit gmm fit --in "${gmm}/feat.csv" --components 2 --standardize --seed 3 --quiet --out model.json)
phm_ok(gmm_score gmm score --model model.json --in "${gmm}/feat.csv" --quiet --out score.csv)
same_as_fixture("gmm --standardize" "${gmm}" model.json score.csv)

set(lstm "${DATA}/lstm/cli_standardize")
phm_ok(lstm_train lstm train --in "${lstm}/seq.csv" --epochs 3 --hidden 3 --standardize --seed 1 --quiet --out weights.json)
phm_ok(lstm_predict lstm predict --weights weights.json --in "${lstm}/seq.csv" --quiet --out pred.csv)
same_as_fixture("lstm --standardize" "${lstm}" weights.json pred.csv)
