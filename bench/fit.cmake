# Included by bench/CMakeLists.txt: benchmark of the fitter (docs/fit.md records the median).
add_executable(fit_bench ${CMAKE_CURRENT_LIST_DIR}/fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE hca_fit benchmark::benchmark_main)
