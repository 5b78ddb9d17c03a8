# fem/ speaks deal.II: the explicit Lagrangian solid.
add_library(fem solid.cc)
target_link_libraries(fem PUBLIC materials OpenMP::OpenMP_CXX)
impact_use_dealii(fem)
