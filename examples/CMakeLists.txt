# Examples that use the library from C++ (each file starts with what it shows and how to run it).
add_executable(user_load_example user_load/user_load_example.cpp)
target_link_libraries(user_load_example PRIVATE shotdyn::models shotdyn::solvers shotdyn_warnings)
if(SHOTDYN_BUILD_TESTS)
  add_test(NAME example.user_load COMMAND user_load_example ${CMAKE_CURRENT_SOURCE_DIR}/user_load/spring_mass.toml)
  set_tests_properties(example.user_load PROPERTIES LABELS examples TIMEOUT 120)
endif()
