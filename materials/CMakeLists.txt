add_library(materials eos.cc strength.cc)
target_include_directories(materials PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(materials PUBLIC Eigen3::Eigen)
