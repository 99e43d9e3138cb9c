# The HCA engine: parameters, scene resolution, lattice, laws, stages, run loop.
# Every scene kind's sources are picked up from protocols/ (a new kind adds its files there and its
# row to protocol_table(); nothing here names a kind).
file(GLOB HCA_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/protocols/*.cpp)
add_library(hca_engine STATIC
  params.cpp param_registry.cpp scene.cpp lattice.cpp simulation.cpp stages.cpp filtration.cpp run.cpp
  protocol.cpp validity.cpp ${HCA_PROTOCOL_SOURCES})
target_include_directories(hca_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hca_engine PRIVATE HCA_GIT_DESCRIBE="${HCA_GIT_DESCRIBE}")
# Nothing reads errno after a square root: without it a square root is one instruction, with no
# check and library call behind it (the values are the same: sqrt is correctly rounded)
target_compile_options(hca_engine PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
target_link_libraries(hca_engine PUBLIC fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP
                      Eigen3::Eigen PRIVATE hca_laws_common OpenSSL::Crypto)
