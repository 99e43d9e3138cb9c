# hca_laws_common: the laws that both the engine and the fitter evaluate, header-only and in plain
# numbers, below both (the fitter knows no engine). Included as "hca/laws_common/<law>.hpp".
add_library(hca_laws_common INTERFACE)
target_include_directories(hca_laws_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(hca_laws_common INTERFACE cxx_std_20)
