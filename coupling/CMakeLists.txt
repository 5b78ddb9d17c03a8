# coupling/: FE <-> particles (element conversion; the interface forces and the hybrid step follow).
add_library(coupling convert.cc)
target_link_libraries(coupling PUBLIC fem sph)
