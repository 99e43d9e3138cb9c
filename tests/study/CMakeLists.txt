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
# Fig. 1b (b = 1) and Fig. 2 (the collapse across materials, the forms of C_solid): reduced or quick
# studies end to end, with `hca report`.
if(HCA_STUDY_PYTHON)
  foreach(t fig1b_data fig2_data)
    add_test(NAME study_${t} COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py)
    set_tests_properties(study_${t} PROPERTIES
      ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 300 LABELS study)
  endforeach()
endif()
# Figs. 4, 5 and 7 (the shear scene): the quick studies fig4-quick, fig5-quick and fig7-quick end to
# end, with `hca report` (~45 s on 2 cores).
if(HCA_STUDY_PYTHON)
  add_test(NAME study_shear_quick COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_shear_quick.py)
  # COST: start it early in a fresh tree (no ctest timing history), as the longest study test
  set_tests_properties(study_shear_quick PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300 LABELS study COST 200)
endif()
# The uniaxial results of the engine before the protocol seam (tests/golden/), to 1e-6.
if(HCA_STUDY_PYTHON)
  add_test(NAME golden_uniaxial
           COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_golden_uniaxial.py)
  set_tests_properties(golden_uniaxial PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600 LABELS "study;slow" COST 150)  # one of the longest: started early (see study_shear_quick)
endif()
# The stability map's quick variant: every run ok within its balances, a named stop or a named
# failure (docs/stability.md); ~20-40 s on 2 cores.
if(HCA_STUDY_PYTHON)
  add_test(NAME study_stability_map_quick
           COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_stability_map.py)
  set_tests_properties(study_stability_map_quick PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300 LABELS study)
endif()
