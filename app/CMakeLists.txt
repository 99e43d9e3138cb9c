add_executable(hca hca.cpp run_command.cpp params_command.cpp)
target_include_directories(hca PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hca PRIVATE hca_engine CLI11::CLI11)
# The command-line and report code is not on any hot path (the engine, fitter and sweep libraries
# keep -O3): -O1 cuts its Release compile time by about 30 % (fmt's compile-time format checks).
target_compile_options(hca PRIVATE $<$<CONFIG:Release>:-O1>)
if(HCA_BUILD_SWEEP)
  target_link_libraries(hca PRIVATE hca_sweep)
  target_compile_definitions(hca PRIVATE HCA_HAVE_SWEEP)
endif()
if(HCA_BUILD_FIT)
  target_link_libraries(hca PRIVATE hca_fit)
  target_compile_definitions(hca PRIVATE HCA_HAVE_FIT)
endif()
if(HCA_BUILD_SWEEP AND HCA_BUILD_FIT)
  # `hca fit STUDY.toml` / `hca plot STUDY.toml`: the fitter reads the study's results store.
  target_sources(hca PRIVATE study_table.cpp report_command.cpp report_sections.cpp report_uniaxial.cpp report_shear.cpp
                             report_shear_fig5.cpp report_shear_fig7.cpp report_shear_facts.cpp)
  target_compile_definitions(hca PRIVATE HCA_HAVE_STUDY_FIT)
  # `hca calibrate CALIB.toml`: scene keys fitted to a measured table through a study store (calib/).
  target_sources(hca PRIVATE calibrate_command.cpp ../calib/calibration.cpp ../calib/engine_runs.cpp
                             ../calib/optimize.cpp ../calib/report.cpp)
  target_link_libraries(hca PRIVATE Eigen3::Eigen)
  target_compile_definitions(hca PRIVATE HCA_HAVE_CALIBRATE HCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(HCA_BUILD_STUDY ON PARENT_SCOPE)  # tests/study/ (end-to-end study -> store -> fit) needs both
else()
  set(HCA_BUILD_STUDY OFF PARENT_SCOPE)
endif()
