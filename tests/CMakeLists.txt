include(GoogleTest)

# unit tests of the particle engine and materials: no deal.II
add_executable(unit_tests test_materials.cc test_kernel.cc test_neighbours.cc test_conservation.cc
                          test_asph.cc test_add_particles.cc test_walls.cc)
target_link_libraries(unit_tests PRIVATE problems sph materials GTest::gtest_main)
gtest_discover_tests(unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# tests of the scene reader and of the run loop: these link io/ (deal.II) through the simulation
add_executable(io_tests test_io.cc test_fuzz.cc test_fem_scenes.cc test_hybrid_scenes.cc)
target_link_libraries(io_tests PRIVATE simulation GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE IMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# verification against exact solutions
add_executable(verification_tests test_verification.cc)
target_link_libraries(verification_tests PRIVATE simulation GTest::gtest_main)
target_compile_definitions(verification_tests PRIVATE IMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# `impact` itself: bad input exits with code 2 and names what is wrong; a bad run exits with 3
add_test(NAME cli_checks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh $<TARGET_FILE:impact>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-output/cli)
set_tests_properties(cli_checks PROPERTIES LABELS unit)

# regression: the paper's scenes, run by the real executable, then checked
set(IMPACT_TEST_OUTPUT ${PROJECT_BINARY_DIR}/test-output)
foreach(variant sph asph fem hybrid)
  add_test(NAME run_taylor_plate_${variant}
           COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/taylor_plate/${variant}.prm
                   --output ${IMPACT_TEST_OUTPUT}/taylor_plate_${variant} --quiet)
  set_tests_properties(run_taylor_plate_${variant} PROPERTIES
                       FIXTURES_SETUP taylor_plate_${variant} LABELS regression)
endforeach()

# the same plates with Johnson-Cook iron and its heating (the defaults of `Johnson-Cook`), frames off:
# SPH, ASPH and FE must agree with one another
foreach(variant sph asph fem)
  add_test(NAME run_taylor_plate_${variant}_jc
           COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/taylor_plate/${variant}.prm
                   --output ${IMPACT_TEST_OUTPUT}/taylor_plate_${variant}_jc --quiet
                   --set "Variant=${variant}_jc" --set "Output/Write frames=false"
                   --set "Material 1/Strength=johnson_cook" --set "Material 1/Specific heat=452")
  set_tests_properties(run_taylor_plate_${variant}_jc PROPERTIES
                       FIXTURES_SETUP taylor_plate_jc LABELS regression)
endforeach()

add_test(NAME run_plate_penetration_sph
         COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/plate_penetration/sph.prm
                 --output ${IMPACT_TEST_OUTPUT}/plate_penetration_sph --quiet)
set_tests_properties(run_plate_penetration_sph PROPERTIES FIXTURES_SETUP plate_penetration_sph
                     LABELS regression TIMEOUT 600)

add_test(NAME run_plate_penetration_asph
         COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/plate_penetration/asph.prm
                 --output ${IMPACT_TEST_OUTPUT}/plate_penetration_asph --quiet)
set_tests_properties(run_plate_penetration_asph PROPERTIES FIXTURES_SETUP plate_penetration_asph
                     LABELS regression TIMEOUT 900)

add_test(NAME run_plate_penetration_hybrid
         COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/plate_penetration/hybrid.prm
                 --output ${IMPACT_TEST_OUTPUT}/plate_penetration_hybrid --quiet)
set_tests_properties(run_plate_penetration_hybrid PROPERTIES FIXTURES_SETUP plate_penetration_hybrid
                     LABELS regression TIMEOUT 600)

add_test(NAME run_taylor_bar_3d_fem
         COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/taylor_bar_3d/fem.prm
                 --output ${IMPACT_TEST_OUTPUT}/taylor_bar_3d_fem --quiet)
set_tests_properties(run_taylor_bar_3d_fem PROPERTIES FIXTURES_SETUP taylor_bar_3d_fem
                     LABELS regression TIMEOUT 600)

# the 3D Taylor bar as particles, at twice the FE section's spacing (10 across, 2720 particles):
# the particles and the mesh must agree
foreach(variant sph asph)
  add_test(NAME run_taylor_bar_3d_${variant}
           COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/taylor_bar_3d/${variant}.prm
                   --output ${IMPACT_TEST_OUTPUT}/taylor_bar_3d_${variant}_coarse --quiet
                   --set "Variant=${variant}_coarse" --set "Body 1/Spacing=0.00076")
  set_tests_properties(run_taylor_bar_3d_${variant} PROPERTIES
                       FIXTURES_SETUP taylor_bar_3d_particles LABELS regression TIMEOUT 600)
endforeach()

# the 3D hybrid bar (hybrid.prm: its elements convert into ASPH particles) and the FE bar, to 30 us
foreach(variant fem hybrid)
  add_test(NAME run_taylor_bar_3d_${variant}_30us
           COMMAND impact run ${PROJECT_SOURCE_DIR}/problems/taylor_bar_3d/${variant}.prm
                   --output ${IMPACT_TEST_OUTPUT}/taylor_bar_3d_${variant}_30us --quiet
                   --set "Variant=${variant}_30us" --set "Output/Write frames=false"
                   --set "Time/End time=3e-5")
  set_tests_properties(run_taylor_bar_3d_${variant}_30us PROPERTIES
                       FIXTURES_SETUP taylor_bar_3d_30us LABELS regression TIMEOUT 600)
endforeach()

add_executable(regression_tests test_regression.cc)
target_link_libraries(regression_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
add_test(NAME regression_taylor_plate_sph COMMAND regression_tests --gtest_filter=TaylorPlate.Sph*)
set_tests_properties(regression_taylor_plate_sph PROPERTIES FIXTURES_REQUIRED taylor_plate_sph
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_plate_penetration_sph COMMAND regression_tests --gtest_filter=PlatePenetration.Sph*)
set_tests_properties(regression_plate_penetration_sph PROPERTIES FIXTURES_REQUIRED plate_penetration_sph
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_plate_penetration_asph COMMAND regression_tests --gtest_filter=PlatePenetration.Asph*)
set_tests_properties(regression_plate_penetration_asph PROPERTIES FIXTURES_REQUIRED plate_penetration_asph
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_plate_penetration_hybrid COMMAND regression_tests --gtest_filter=PlatePenetration.Hybrid*)
set_tests_properties(regression_plate_penetration_hybrid PROPERTIES FIXTURES_REQUIRED plate_penetration_hybrid
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_plate_fem COMMAND regression_tests --gtest_filter=TaylorPlate.Fem*)
set_tests_properties(regression_taylor_plate_fem PROPERTIES FIXTURES_REQUIRED taylor_plate_fem
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_plate_hybrid COMMAND regression_tests --gtest_filter=TaylorPlate.Hybrid*)
set_tests_properties(regression_taylor_plate_hybrid PROPERTIES FIXTURES_REQUIRED taylor_plate_hybrid
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_plate_methods COMMAND regression_tests --gtest_filter=TaylorPlate.MethodsAgree*)
set_tests_properties(regression_taylor_plate_methods PROPERTIES
                     FIXTURES_REQUIRED "taylor_plate_sph;taylor_plate_asph;taylor_plate_fem;taylor_plate_hybrid"
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_plate_jc COMMAND regression_tests --gtest_filter=TaylorPlate.JohnsonCook*)
set_tests_properties(regression_taylor_plate_jc PROPERTIES FIXTURES_REQUIRED taylor_plate_jc
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_bar_3d COMMAND regression_tests --gtest_filter=TaylorBar3d.*)
set_tests_properties(regression_taylor_bar_3d PROPERTIES
                     FIXTURES_REQUIRED "taylor_bar_3d_fem;taylor_bar_3d_particles;taylor_bar_3d_30us"
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)
add_test(NAME regression_taylor_plate_asph COMMAND regression_tests --gtest_filter=TaylorPlate.Asph*)
set_tests_properties(regression_taylor_plate_asph PROPERTIES FIXTURES_REQUIRED taylor_plate_asph
                     ENVIRONMENT IMPACT_TEST_OUTPUT=${IMPACT_TEST_OUTPUT} LABELS regression)

# ParaView opens the series and renders the last frame. Each test starts its search for a free X
# display at its own number: an X server of the test before may still hold the socket of the
# display it had (a new Xvfb on it fails and pvbatch meets the dying one). The wrapper tries once
# more, on another display, if pvbatch still finds its server gone.
find_program(PVBATCH pvbatch)
find_program(XVFB_RUN xvfb-run)
if(PVBATCH AND XVFB_RUN)
  add_test(NAME paraview_taylor_plate_sph
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 91
                   ${CMAKE_CURRENT_SOURCE_DIR}/paraview_check.py
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_sph/taylor_plate_sph.pvd
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_sph/final_plastic_strain.png)
  set_tests_properties(paraview_taylor_plate_sph PROPERTIES FIXTURES_REQUIRED taylor_plate_sph
                       LABELS regression TIMEOUT 300)
  add_test(NAME paraview_taylor_plate_asph_ellipses
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 93
                   ${CMAKE_CURRENT_SOURCE_DIR}/paraview_ellipses.py
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_asph/taylor_plate_asph.pvd
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_asph/final_ellipses.png)
  add_test(NAME paraview_plate_penetration_sph
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 95
                   ${CMAKE_CURRENT_SOURCE_DIR}/paraview_penetration.py
                   ${IMPACT_TEST_OUTPUT}/plate_penetration_sph/plate_penetration_sph.pvd
                   ${IMPACT_TEST_OUTPUT}/plate_penetration_sph/debris_cloud.png)
  set_tests_properties(paraview_plate_penetration_sph PROPERTIES
                       FIXTURES_REQUIRED plate_penetration_sph LABELS regression TIMEOUT 300)
  set_tests_properties(paraview_taylor_plate_asph_ellipses PROPERTIES
                       FIXTURES_REQUIRED taylor_plate_asph LABELS regression TIMEOUT 300)
  add_test(NAME paraview_taylor_plate_hybrid
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 97
                   ${CMAKE_CURRENT_SOURCE_DIR}/paraview_hybrid.py
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_hybrid/taylor_plate_hybrid.pvd
                   ${IMPACT_TEST_OUTPUT}/taylor_plate_hybrid/final_hybrid.png)
  set_tests_properties(paraview_taylor_plate_hybrid PROPERTIES FIXTURES_REQUIRED taylor_plate_hybrid
                       LABELS regression TIMEOUT 300)
  add_test(NAME paraview_taylor_bar_3d_sph
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 101
                   ${CMAKE_CURRENT_SOURCE_DIR}/paraview_bar3d.py
                   ${IMPACT_TEST_OUTPUT}/taylor_bar_3d_sph_coarse/taylor_bar_3d_sph_coarse.pvd
                   ${IMPACT_TEST_OUTPUT}/taylor_bar_3d_sph_coarse/final_slab.png 0.00076)
  set_tests_properties(paraview_taylor_bar_3d_sph PROPERTIES FIXTURES_REQUIRED taylor_bar_3d_particles
                       LABELS regression TIMEOUT 300)
  foreach(run taylor_plate_fem taylor_bar_3d_fem)
    add_test(NAME paraview_${run}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_on_xvfb.sh ${XVFB_RUN} ${PVBATCH} 99
                     ${CMAKE_CURRENT_SOURCE_DIR}/paraview_mesh.py
                     ${IMPACT_TEST_OUTPUT}/${run}/${run}.pvd ${IMPACT_TEST_OUTPUT}/${run}/final_mesh.png)
    set_tests_properties(paraview_${run} PROPERTIES FIXTURES_REQUIRED ${run} LABELS regression TIMEOUT 300)
  endforeach()
endif()

# the FE solid (deal.II)
add_executable(fem_tests test_fem.cc)
target_link_libraries(fem_tests PRIVATE fem GTest::gtest_main)
gtest_discover_tests(fem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# the stability suite: stiff and extreme cases
add_executable(stability_tests test_stability.cc)
target_link_libraries(stability_tests PRIVATE simulation GTest::gtest_main)
target_compile_definitions(stability_tests PRIVATE IMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stability_tests PROPERTIES LABELS stability DISCOVERY_TIMEOUT 60)

# FE -> particle conversion
add_executable(coupling_tests test_coupling.cc test_hybrid.cc)
target_link_libraries(coupling_tests PRIVATE coupling GTest::gtest_main)
gtest_discover_tests(coupling_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
