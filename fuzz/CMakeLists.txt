# libFuzzer harnesses (docs/reliability.md): configured with -DHCA_FUZZ=ON and clang++ (the top
# CMakeLists.txt then builds every library with ASan, UBSan and coverage feedback).
#   fuzz/run.sh BUILD_DIR SECONDS   runs each harness on its corpus (fuzz/corpus/<harness>/).
set(HCA_FUZZERS scene_fuzz study_fuzz expr_fuzz fit_csv_fuzz)
foreach(f ${HCA_FUZZERS})
  add_executable(${f} ${f}.cpp)
  target_include_directories(${f} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${f} PRIVATE HCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(scene_fuzz PRIVATE hca_engine)
target_link_libraries(study_fuzz PRIVATE hca_sweep)
target_link_libraries(expr_fuzz PRIVATE hca_sweep)
target_link_libraries(fit_csv_fuzz PRIVATE hca_fit)
add_custom_target(fuzzers DEPENDS ${HCA_FUZZERS})
