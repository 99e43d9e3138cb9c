# Tests of a study's data end to end (sweep -> store -> fit): the data behind Fig. 1
# (docs/results.md). Needs both sweep/ and fit/ (tests/CMakeLists.txt adds this folder only then)
# and Debian's /usr/bin/python3 (3.11, for tomllib).
if(NOT (HCA_BUILD_FIT AND HCA_BUILD_SWEEP))
  return()
endif()
find_program(HCA_STUDY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HCA_STUDY_PYTHON)
  return()
endif()

# hca_study_test(NAME SCRIPT TIMEOUT LABELS [COST]): a Python study test driving the hca binary.
# COST starts the longest ones early in a fresh tree (no ctest timing history).
function(hca_study_test name script timeout labels)
  add_test(NAME ${name} COMMAND ${HCA_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1" TIMEOUT ${timeout} LABELS "${labels}")
  if(ARGC GREATER 4)
    set_tests_properties(${name} PROPERTIES COST ${ARGV4})
  endif()
endfunction()

# Fig. 1a quick: the data behind Fig. 1.
hca_study_test(study_fig1_data test_fig1_data.py 300 "study;slow")
# Fig. 1b (b = 1) and Fig. 2 (the collapse across materials, the forms of C_solid): reduced or quick
# studies end to end, with `hca report`.
hca_study_test(study_fig1b_data test_fig1b_data.py 300 study)
hca_study_test(study_fig2_data test_fig2_data.py 300 study)
# Figs. 4, 5 and 7 (the shear scene): the quick studies fig4-quick, fig5-quick and fig7-quick end to
# end, with `hca report` (~45 s on 2 cores; the longest study test).
hca_study_test(study_shear_quick test_shear_quick.py 300 study 200)
# The uniaxial results of the engine before the protocol seam (tests/golden/), to 1e-6 (~20 s).
hca_study_test(golden_uniaxial test_golden_uniaxial.py 600 "study;slow" 40)
# The stability map's quick variant: every run ok within its balances, a named stop or a named
# failure (docs/stability.md); ~20-40 s on 2 cores.
hca_study_test(study_stability_map_quick test_stability_map.py 300 study)
# Drawn fits must not invent features: every eq. 15 line of the committed shear figures stays within
# its residual scale of its neighbouring points (results/*/report.json "drawn_fits"; ~0.1 s).
hca_study_test(study_drawn_fits test_drawn_fits.py 60 study)
# Every committed study file expands (hca sweep --dry-run), and the fast Fig. 1 studies are their
# full ones' design with the mass scaling only (~2 s).
hca_study_test(study_files test_study_files.py 120 study)
