# Each area's tests live in their own folder with their own executable.
foreach(area engine fit sweep study)  # study: needs fit and sweep (HCA_BUILD_STUDY, app/CMakeLists.txt)
  string(TOUPPER ${area} AREA)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt AND (area STREQUAL "engine" OR HCA_BUILD_${AREA}))
    add_subdirectory(${area})
  endif()
endforeach()
