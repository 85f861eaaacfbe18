# Examples that use the library from C++ (each file starts with what it shows and how to run it).
add_executable(user_load_example user_load/user_load_example.cpp)
target_link_libraries(user_load_example PRIVATE shotdyn::models shotdyn::solvers shotdyn_warnings)
if(SHOTDYN_BUILD_TESTS)
  add_test(NAME example.user_load COMMAND user_load_example ${CMAKE_CURRENT_SOURCE_DIR}/user_load/spring_mass.toml)
  set_tests_properties(example.user_load PROPERTIES LABELS examples TIMEOUT 120)
endif()

add_executable(shot_in_code_example shot_in_code/shot_in_code_example.cpp)
target_link_libraries(shot_in_code_example PRIVATE shotdyn::models shotdyn::solvers shotdyn_warnings)
target_compile_definitions(shot_in_code_example PRIVATE SHOTDYN_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
if(SHOTDYN_BUILD_TESTS)
  # Three runs of the 30 mm round to shot exit, < 1 s in all (measured); the timeout leaves room for a busy machine.
  add_test(NAME example.shot_in_code COMMAND shot_in_code_example ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(example.shot_in_code PROPERTIES LABELS examples TIMEOUT 120)
endif()
