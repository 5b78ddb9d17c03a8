# coupling/: FE <-> particles: element conversion, the interface forces, the hybrid step.
add_library(coupling convert.cc hybrid.cc)
target_link_libraries(coupling PUBLIC fem sph)
