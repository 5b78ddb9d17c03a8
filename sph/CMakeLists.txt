add_library(sph neighbour_search.cc particle_system.cc)
target_link_libraries(sph PUBLIC materials OpenMP::OpenMP_CXX)
