# Tests of the real shotdyn program: exit codes, messages, outputs, stopping, determinism.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(apps_tests ${sources})
target_link_libraries(apps_tests PRIVATE shotdyn::core nlohmann_json::nlohmann_json GTest::gtest_main
                      shotdyn_test_support shotdyn_warnings)
target_compile_definitions(apps_tests PRIVATE SHOTDYN_PROGRAM="$<TARGET_FILE:shotdyn>")
add_dependencies(apps_tests shotdyn)
gtest_discover_tests(apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS apps)
if(SHOTDYN_MPI)
  target_compile_definitions(apps_tests PRIVATE SHOTDYN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# ParaView output read back by VTK's own readers (Debian's python3-vtk9 under Debian's
# interpreter; a python3 earlier on PATH may not see it) and checked against the run's
# snapshot CSVs and case file: a bent (tabulated) bore, the same bore moving, a straight bore, a rifled round
# (spun fast, so the spin-axes field is turned by a large angle; three sections, so the
# radius steps), and no bore. The fired rounds run on their old coarse meshes and tolerances: the
# files' contents, not the converged answer, are under test, and the shipped 320 + 96 at rtol
# 1e-7 takes minutes under AddressSanitizer (CI's sanitizer step).
set(SHOTDYN_TEST_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with numpy and python3-vtk9, for the ParaView test")
set(paraview_check ${CMAKE_CURRENT_SOURCE_DIR}/paraview_readback.py)
set(paraview_out ${CMAKE_CURRENT_BINARY_DIR}/paraview)
add_test(NAME apps.paraview.bent_bore
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/apfsds_120mm_bent_barrel.toml ${paraview_out}/bent_bore
                 --set "output.snapshot_times=[0.0, 1.5e-3, 3.0e-3, 5.0e-3]"
                 --set part.penetrator.elements=40 --set part.sabot.elements=12 --set solver.rtol=1e-5)
add_test(NAME apps.paraview.moving_bore  # the bent barrel, also moved by the full example's motion table
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/apfsds_120mm_bent_barrel.toml ${paraview_out}/moving_bore
                 --set "bore.motion.table=\"${CMAKE_CURRENT_SOURCE_DIR}/../data/cases/good/bore_motion.csv\""
                 --set bore.motion.pivot_x=1.2
                 --set part.penetrator.elements=40 --set part.sabot.elements=12 --set solver.rtol=1e-5)
add_test(NAME apps.paraview.straight_bore
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/apfsds_120mm.toml ${paraview_out}/straight_bore
                 --set part.penetrator.elements=40 --set part.sabot.elements=12 --set solver.rtol=1e-5)
add_test(NAME apps.paraview.rifled
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/rifled_30mm.toml ${paraview_out}/rifled
                 --set "output.snapshot_times=[0.0, 1e-3, 2e-3, 3e-3]"
                 --set part.projectile.elements=12 --set solver.rtol=1e-5)
add_test(NAME apps.paraview.no_bore
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/whirl_rod_free.toml ${paraview_out}/no_bore
                 --set run.t_end=0.02 --set output.interval=1e-3 --set "output.snapshot_times=[0.0, 0.01, 0.02]")
add_test(NAME apps.paraview.tank_gun  # a [barrel]: its own frame per snapshot; coarse shot and barrel
         COMMAND ${SHOTDYN_TEST_PYTHON} ${paraview_check} $<TARGET_FILE:shotdyn>
                 ${PROJECT_SOURCE_DIR}/cases/tank_gun_120mm.toml ${paraview_out}/tank_gun
                 --set "output.snapshot_times=[0.0, 1.5e-3, 3.0e-3]" --set run.t_end=3.0e-3
                 --set part.penetrator.elements=20 --set part.sabot.elements=8 --set barrel.elements=30
                 --set solver.rtol=1e-5)
set_tests_properties(apps.paraview.bent_bore apps.paraview.moving_bore apps.paraview.straight_bore apps.paraview.rifled apps.paraview.no_bore
                     apps.paraview.tank_gun
                     PROPERTIES LABELS apps TIMEOUT 120)
