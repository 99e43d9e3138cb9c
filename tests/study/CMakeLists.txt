# Tests of a study's data end to end (sweep -> store -> fit): the data behind Fig. 1
# (docs/results.md). Needs both sweep/ and fit/ (tests/CMakeLists.txt adds this folder only then)
# and Debian's /usr/bin/python3 (3.11, for tomllib).
if(NOT (HCA_BUILD_FIT AND HCA_BUILD_SWEEP))
  return()
endif()
find_program(HCA_STUDY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HCA_STUDY_PYTHON)
  add_test(NAME study_fig1_data
           COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_fig1_data.py)
  set_tests_properties(study_fig1_data PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300 LABELS "study;slow")
endif()
# The uniaxial results of the engine before the protocol seam (tests/golden/), to 1e-6.
if(HCA_STUDY_PYTHON)
  add_test(NAME golden_uniaxial
           COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_golden_uniaxial.py)
  set_tests_properties(golden_uniaxial PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600 LABELS "study;slow")
endif()
