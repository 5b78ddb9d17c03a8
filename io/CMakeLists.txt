# io/ speaks deal.II (ParameterHandler) and VTK (particle files and their PVD records); the particle
# engine does not. (The FE runs' PVD records are deal.II's, written in apps/.)
add_library(io parameters.cc output.cc summary.cc progress.cc checkpoint.cc)
target_link_libraries(io PUBLIC problems fem coupling nlohmann_json::nlohmann_json
                      PRIVATE ${VTK_LIBRARIES})
impact_use_dealii(io)
