add_library(simulation simulation.cc fem_simulation.cc hybrid_simulation.cc)
target_link_libraries(simulation PUBLIC io problems sph fem coupling OpenMP::OpenMP_CXX)

add_executable(impact impact.cc)
target_link_libraries(impact PRIVATE simulation io)
if(TARGET CLI11::CLI11)
  target_link_libraries(impact PRIVATE CLI11::CLI11)
endif()
set_target_properties(impact PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `impact list` lists the source tree's scenes when run outside it
target_compile_definitions(impact PRIVATE IMPACT_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
