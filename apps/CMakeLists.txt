# The shotdyn command-line program.
# The built-in default round is cases/apfsds_120mm.toml, compiled in as text.
set(SHOTDYN_DEFAULT_CASE ${PROJECT_SOURCE_DIR}/cases/apfsds_120mm.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHOTDYN_DEFAULT_CASE})
file(READ ${SHOTDYN_DEFAULT_CASE} SHOTDYN_DEFAULT_CASE_TEXT)
configure_file(shotdyn/default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp @ONLY)
add_executable(shotdyn
  shotdyn/main.cpp
  shotdyn/run_command.cpp
  shotdyn/interrupt.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp
  shotdyn/launch_report.cpp
  shotdyn/progress.cpp
  shotdyn/plot_command.cpp
  shotdyn/info_command.cpp
  shotdyn/sweep_command.cpp
  shotdyn/child_runs.cpp
  shotdyn/converge_command.cpp
  shotdyn/converge_plan.cpp
  shotdyn/converge_analysis.cpp
  shotdyn/converge_outputs.cpp
  shotdyn/ensemble.cpp
  shotdyn/sensitivity_command.cpp
  shotdyn/sweep_comm.cpp
)
target_link_libraries(shotdyn PRIVATE shotdyn::models shotdyn::solvers CLI11::CLI11 nlohmann_json::nlohmann_json shotdyn_warnings)
if(SHOTDYN_MPI)
  target_link_libraries(shotdyn PRIVATE MPI::MPI_CXX)
  set_source_files_properties(shotdyn/sweep_comm.cpp PROPERTIES COMPILE_DEFINITIONS SHOTDYN_HAVE_MPI)
endif()
# `shotdyn plot` runs tools/plot_run.py with Debian's interpreter (it sees python3-matplotlib).
set(SHOTDYN_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with matplotlib, for shotdyn plot")
set_source_files_properties(shotdyn/plot_command.cpp PROPERTIES COMPILE_DEFINITIONS
  "SHOTDYN_PLOT_PYTHON=\"${SHOTDYN_PLOT_PYTHON}\";SHOTDYN_SOURCE_SCRIPT=\"${PROJECT_SOURCE_DIR}/tools/plot_run.py\"")
install(TARGETS shotdyn RUNTIME DESTINATION bin)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_run.py DESTINATION share/shotdyn)
