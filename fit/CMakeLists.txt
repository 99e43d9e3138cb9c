# hca_fit: fitting the paper's strength laws (eqs. 13-15) and the collapse analysis of eq. 12.
add_library(hca_fit STATIC
  table.cpp
  solver.cpp
  laws.cpp
  fit_law.cpp
  eq15.cpp
  report.cpp
  collapse.cpp
  collapse_report.cpp
  c_solid_form.cpp
  plot.cpp
  fit_cli.cpp
  shear_facts.cpp
  drawn_line.cpp
)
# Public include dir = project root, so code includes "fit/xxx.hpp".
get_filename_component(HCA_FIT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
target_include_directories(hca_fit PUBLIC "${HCA_FIT_ROOT}")
# The plot command runs ${HCA_SOURCE_DIR}/scripts/plot_fit.py (same as CMAKE_SOURCE_DIR in the project build).
target_compile_definitions(hca_fit PRIVATE HCA_SOURCE_DIR="${HCA_FIT_ROOT}")
target_compile_features(hca_fit PUBLIC cxx_std_20)
target_link_libraries(hca_fit PUBLIC NLopt::nlopt GSL::gsl fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11
                      PRIVATE hca_laws_common)
