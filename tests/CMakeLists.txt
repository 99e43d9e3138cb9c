# Each area's tests live in their own folder with their own executable.
foreach(area engine fit sweep study)  # study: needs fit and sweep (HCA_BUILD_STUDY, app/CMakeLists.txt)
  string(TOUPPER ${area} AREA)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt AND (area STREQUAL "engine" OR HCA_BUILD_${AREA}))
    add_subdirectory(${area})
  endif()
endforeach()
if(HCA_BUILD_STUDY)  # `hca calibrate` is built with sweep/ and fit/ together (app/CMakeLists.txt)
  add_subdirectory(calibrate)
endif()
# The test code itself is not timed (the libraries it tests keep their flags): -O1 in Release, for
# the compile time of the CI budget (docs/reliability.md).
foreach(t engine_tests fit_tests sweep_tests)
  if(TARGET ${t})
    target_compile_options(${t} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endforeach()
