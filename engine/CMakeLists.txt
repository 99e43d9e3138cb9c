# The HCA engine: parameters, scene resolution, lattice, laws, stages, run loop.
add_library(hca_engine STATIC
  params.cpp param_registry.cpp scene.cpp lattice.cpp simulation.cpp stages.cpp filtration.cpp run.cpp
  protocol.cpp protocols/uniaxial.cpp protocols/shear.cpp)
target_include_directories(hca_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hca_engine PRIVATE HCA_GIT_DESCRIBE="${HCA_GIT_DESCRIBE}")
target_link_libraries(hca_engine PUBLIC fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP
                      Eigen3::Eigen PRIVATE hca_laws_common OpenSSL::Crypto)
