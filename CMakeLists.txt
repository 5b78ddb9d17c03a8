cmake_minimum_required(VERSION 3.20)
project(impact LANGUAGES CXX)

# @file CMakeLists.txt
# @brief One project, one library target per folder, one executable `impact`.
# Dependencies point one way: materials <- sph <- (coupling) ; io and apps on top.

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
# Debian 12's libvtk9-dev conflicts with python3-paraview: link ParaView's own VTK build.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser
             PATHS /usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk)
find_package(CLI11 QUIET)
find_package(GTest REQUIRED)

# deal.II's compile flags are attached only to the targets that speak deal.II (io/, apps/, fem/),
# so the particle engine and the materials compile without its headers.
function(impact_use_dealii target)
  target_include_directories(${target} SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_link_libraries(${target} PUBLIC ${DEAL_II_LIBRARIES_DEBUG})
    target_compile_definitions(${target} PUBLIC DEBUG)
  else()
    target_link_libraries(${target} PUBLIC ${DEAL_II_LIBRARIES_RELEASE})
  endif()
endfunction()

add_subdirectory(materials)
add_subdirectory(sph)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(problems)
add_subdirectory(io)
add_subdirectory(apps)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
