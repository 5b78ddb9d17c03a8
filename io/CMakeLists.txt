# io/ speaks deal.II (ParameterHandler, PVD records) and VTK; the particle engine does not.
add_library(io parameters.cc output.cc summary.cc progress.cc checkpoint.cc)
target_link_libraries(io PUBLIC problems fem coupling nlohmann_json::nlohmann_json
                      PRIVATE ${VTK_LIBRARIES})
impact_use_dealii(io)
