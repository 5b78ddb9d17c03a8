add_library(problems builders.cc observables.cc)
target_link_libraries(problems PUBLIC sph)
