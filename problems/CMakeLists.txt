add_library(problems builders.cc observables.cc exact/riemann.cc exact/piston.cc)
target_link_libraries(problems PUBLIC sph)
