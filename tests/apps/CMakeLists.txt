# Tests of the real shotdyn program: exit codes, messages, outputs.
add_executable(apps_tests shotdyn_program_test.cpp solver_choice_test.cpp)
target_link_libraries(apps_tests PRIVATE GTest::gtest_main shotdyn_test_support shotdyn_warnings)
target_compile_definitions(apps_tests PRIVATE SHOTDYN_PROGRAM="$<TARGET_FILE:shotdyn>")
add_dependencies(apps_tests shotdyn)
gtest_discover_tests(apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS apps)
