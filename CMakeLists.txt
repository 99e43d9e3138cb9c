cmake_minimum_required(VERSION 3.25)
project(hca VERSION 0.1.0 LANGUAGES C CXX)

# Hybrid-cellular-automata toolkit: engine (2D MCA/HCA solid + pore fluid), sweep, fit, plot.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HCA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HCA_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang++; implies HCA_SANITIZE)" OFF)
option(HCA_BUILD_TESTS "Build the test suite" ON)
option(HCA_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(HCA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HCA_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (Debian clang-14, "
                        "libclang-rt-14-dev); this build uses ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(HCA_SANITIZE ON CACHE BOOL "Build with AddressSanitizer and UndefinedBehaviorSanitizer" FORCE)
  # Coverage feedback for libFuzzer in every library; the harnesses link -fsanitize=fuzzer
  # (fuzz/CMakeLists.txt). Tests of the same build run with it unchanged (ASan's runtime has the
  # coverage callbacks).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(HCA_SANITIZE)
  # GCC's `undefined` group leaves float-cast-overflow out (an out-of-range double -> int cast,
  # e.g. a sub-step count); no recovery, so that any report ends the process and fails the test.
  set(HCA_SANITIZERS address,undefined,float-cast-overflow)
  add_compile_options(-fsanitize=${HCA_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HCA_SANITIZERS} -fno-sanitize-recover=all)
  add_compile_options(-g1)  # line numbers in the reports, little build time
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(MPI COMPONENTS CXX)

# Code version baked into every run record (provenance, run id).
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE HCA_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT HCA_GIT_DESCRIBE)
  set(HCA_GIT_DESCRIBE "unknown")
endif()

option(HCA_BUILD_FIT "Build fit/ (the strength-law fitter)" ON)
option(HCA_BUILD_SWEEP "Build sweep/ (studies, store, scheduler)" ON)
add_subdirectory(laws-common)  # below engine/ and fit/: both link it
add_subdirectory(engine)
if(HCA_BUILD_FIT)
  add_subdirectory(fit)
endif()
if(HCA_BUILD_SWEEP)
  add_subdirectory(sweep)
endif()
add_subdirectory(app)

if(HCA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(HCA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(HCA_FUZZ)
  add_subdirectory(fuzz)
endif()
