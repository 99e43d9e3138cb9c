# fit_tests: GoogleTest suite of the hca_fit library (coverage, collapse, determinism, bad input).
add_executable(fit_tests
  test_coverage.cpp
  test_collapse.cpp
  test_inputs.cpp
  test_c_solid_form.cpp
  test_eq15.cpp
  test_shear_facts.cpp
  test_drawn_line.cpp
)
target_link_libraries(fit_tests PRIVATE hca_fit GTest::gtest_main)
target_compile_definitions(fit_tests PRIVATE HCA_FIT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(fit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS unit)
