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
