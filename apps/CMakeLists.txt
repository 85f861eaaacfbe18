# The shotdyn command-line program.
add_executable(shotdyn
  shotdyn/main.cpp
  shotdyn/run_command.cpp
  shotdyn/interrupt.cpp
  shotdyn/default_case.cpp
)
target_link_libraries(shotdyn PRIVATE shotdyn::models shotdyn::solvers CLI11::CLI11 nlohmann_json::nlohmann_json shotdyn_warnings)
install(TARGETS shotdyn RUNTIME DESTINATION bin)
