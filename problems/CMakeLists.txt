add_library(problems builders.cc observables.cc exact/riemann.cc)
target_link_libraries(problems PUBLIC sph)
