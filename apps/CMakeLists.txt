# The shotdyn command-line program.
# The built-in default round is cases/apfsds_120mm.toml, compiled in as text.
set(SHOTDYN_DEFAULT_CASE ${PROJECT_SOURCE_DIR}/cases/apfsds_120mm.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHOTDYN_DEFAULT_CASE})
file(READ ${SHOTDYN_DEFAULT_CASE} SHOTDYN_DEFAULT_CASE_TEXT)
configure_file(shotdyn/default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp @ONLY)
add_executable(shotdyn
  shotdyn/main.cpp
  shotdyn/run_command.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp
  shotdyn/launch_report.cpp
  shotdyn/progress.cpp
  shotdyn/info_command.cpp
  shotdyn/sweep_command.cpp
  shotdyn/sweep_comm.cpp
)
target_link_libraries(shotdyn PRIVATE shotdyn::models shotdyn::solvers CLI11::CLI11 nlohmann_json::nlohmann_json shotdyn_warnings)
install(TARGETS shotdyn RUNTIME DESTINATION bin)
