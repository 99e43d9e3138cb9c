# hca_sweep: parametric studies of scenes. Study files (factors, derived settings), expansion into
# points with run ids, the SQLite results store, HDF5/XDMF fields, the local thread pool, the MPI
# task farm and the `hca sweep|status|merge|export` commands.
add_library(hca_sweep STATIC
  expr.cpp
  factors.cpp
  study.cpp
  design.cpp
  store.cpp
  store_view.cpp
  query.cpp
  fits.cpp
  merge.cpp
  fields.cpp
  progress.cpp
  executor.cpp
  mpi_farm.cpp
  runner.cpp
  interrupt.cpp
  inspect.cpp
  sweep_cli.cpp
)
target_include_directories(hca_sweep PUBLIC ${PROJECT_SOURCE_DIR})
# Orchestration, readers and the store: no hot path (the engine runs in hca_engine at -O3), so -O1 in
# Release, which cuts its compile time (the CI budget, docs/reliability.md).
target_compile_options(hca_sweep PRIVATE $<$<CONFIG:Release>:-O1>)
target_link_libraries(hca_sweep PUBLIC hca_engine SQLite::SQLite3 ${HDF5_LIBRARIES} GSL::gsl
                      fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 PkgConfig::TOMLPP)
target_include_directories(hca_sweep SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
# muParser evaluates the [derive] expressions (expr.cpp); Debian's libmuparser-dev.
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
target_link_libraries(hca_sweep PRIVATE PkgConfig::MUPARSER)
find_package(Threads REQUIRED)
target_link_libraries(hca_sweep PUBLIC Threads::Threads)
if(MPI_FOUND)
  target_link_libraries(hca_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(hca_sweep PUBLIC HCA_HAVE_MPI)
endif()
