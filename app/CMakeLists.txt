add_executable(hca hca.cpp run_command.cpp)
target_include_directories(hca PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hca PRIVATE hca_engine CLI11::CLI11)
