add_executable(bench_taylor bench_taylor.cc)
target_link_libraries(bench_taylor PRIVATE simulation)
target_compile_definitions(bench_taylor PRIVATE IMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_taylor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
