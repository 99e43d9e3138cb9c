# Tests of sweep/: unit tests (GoogleTest) and end-to-end tests that drive the real `hca` binary
# from Python scripts (Debian's /usr/bin/python3 with h5py; exit 77 = skipped).
add_executable(sweep_tests test_expand.cpp test_run_id.cpp test_store.cpp test_fits.cpp test_query.cpp)
target_link_libraries(sweep_tests PRIVATE hca_sweep GTest::gtest_main)
target_compile_definitions(sweep_tests PRIVATE HCA_SWEEP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(sweep_tests PROPERTIES LABELS unit)

find_program(HCA_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HCA_SYSTEM_PYTHON)
  foreach(t malformed failures resume jobs fields mpi_shards mpi_faults cli inspect grow derive run_fields
            design_limits store_open merge_atomic profiles status_class contract reuse validity_fit)
    add_test(NAME sweep_${t}
             COMMAND ${HCA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py)
    # Labels (docs/reliability.md): the tests that only read studies (no run) are `unit`; the
    # others run small studies (`study`).
    if(t MATCHES "^(malformed|derive|design_limits)$")
      set(kind unit)
    else()
      set(kind study)
    endif()
    set_tests_properties(sweep_${t} PROPERTIES
      ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
      SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS "sweep;${kind}")
  endforeach()
endif()
if(HCA_SYSTEM_PYTHON)
  # Crash safety (docs/reliability.md): the short variant; the measured figures come from the
  # default --kills 20 run by hand.
  add_test(NAME sweep_crash_safety
           COMMAND ${HCA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/crash_safety.py --kills 5 --reps 10)
  set_tests_properties(sweep_crash_safety PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300 LABELS "sweep;study;slow")
endif()
if(HCA_SYSTEM_PYTHON)
  # The newcomer's session of README.md, extracted from the README and run as written.
  add_test(NAME readme_session COMMAND ${HCA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_session.py)
  set_tests_properties(readme_session PROPERTIES
    ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300 LABELS "sweep;readme;study")
endif()
