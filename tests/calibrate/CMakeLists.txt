# Tests of `hca calibrate` (calib/): end-to-end Python scripts driving the real binary on a tiny
# saturated sample (tests/calibrate/data/tiny-wet.toml). Needs sweep/ and fit/ (HCA_BUILD_STUDY).
find_program(HCA_CALIB_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HCA_CALIB_PYTHON)
  foreach(t recover kill bad_input verdict interrupt mpi)
    add_test(NAME calibrate_${t} COMMAND ${HCA_CALIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py)
    set_tests_properties(calibrate_${t} PROPERTIES
      ENVIRONMENT "HCA_BIN=$<TARGET_FILE:hca>;PYTHONDONTWRITEBYTECODE=1"
      SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS "calibrate;study")
  endforeach()
endif()
