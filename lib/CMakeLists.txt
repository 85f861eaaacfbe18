# shotdyn::core — what is not physics: rotations, sparse pattern and scatter maps,
# the DAE system and solver interfaces, case-file reading, output writers.
add_library(shotdyn_core
  dae/dae_system.cpp
  dae/affine_sensitivity.cpp
  sparse/csc_pattern.cpp
  solve/solver.cpp
  solve/simulate.cpp
  io/case_overrides.cpp
  io/case_reader.cpp
  io/case/bands.cpp
  io/case/barrel.cpp
  io/case/bore.cpp
  io/case/case_table.cpp
  io/case/loads.cpp
  io/case/output.cpp
  io/case/parts.cpp
  io/case/run.cpp
  io/case/sensitivity.cpp
  io/case/solver.cpp
  io/case_checks.cpp
  io/case_input.cpp
  io/csv_table.cpp
  io/csv_writer.cpp
  io/input_error.cpp
  io/number_text.cpp
  io/output_dir.cpp
  io/sweep_reader.cpp
  io/vtk_xml.cpp
  analysis/grid_convergence.cpp
  analysis/jacobian_check.cpp
)
add_library(shotdyn::core ALIAS shotdyn_core)
target_include_directories(shotdyn_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/shotdyn>)
target_link_libraries(shotdyn_core
  PUBLIC Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus shotdyn_warnings)
