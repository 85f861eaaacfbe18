# Tests of the real shotdyn program: exit codes, messages, outputs.
add_executable(apps_tests shotdyn_program_test.cpp shotdyn_workflow_test.cpp)
target_link_libraries(apps_tests PRIVATE GTest::gtest_main shotdyn_test_support nlohmann_json::nlohmann_json shotdyn_warnings)
target_compile_definitions(apps_tests PRIVATE SHOTDYN_PROGRAM="$<TARGET_FILE:shotdyn>")
add_dependencies(apps_tests shotdyn)
gtest_discover_tests(apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS apps)
if(SHOTDYN_MPI)
  target_compile_definitions(apps_tests PRIVATE SHOTDYN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
