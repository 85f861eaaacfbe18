# shotdyn::models — the physics: beam sections and the co-rotational Timoshenko
# element, shot parts and their assembly into a DAE, supports and drives,
# initial conditions, diagnostics (energy, momenta) and the run recorder.
add_library(shotdyn_models
  beam/section.cpp
  beam/beam_element.cpp
  loads/load.cpp
  loads/load_jacobian_check.cpp
  loads/build_loads.cpp
  loads/load_registry.cpp
  loads/part_interface.cpp
  loads/base_pressure.cpp
  loads/rifling_coupling.cpp
  contact/bore.cpp
  contact/band_contact.cpp
  coupling/beam_path.cpp
  coupling/moving_force.cpp
  coupling/band_barrel_contact.cpp
  coupling/rifling_barrel_coupling.cpp
  shot/part_mesh.cpp
  barrel/barrel_mesh.cpp
  barrel/barrel_loads.cpp
  barrel/barrel_contributions.cpp
  barrel/barrel_model.cpp
  barrel/muzzle_motion.cpp
  barrel/sliding_bearing.cpp
  shot/shot_mesh.cpp
  shot/assembler.cpp
  shot/node_inertia.cpp
  shot/beam_contribution.cpp
  shot/pin.cpp
  shot/spin_drive.cpp
  shot/load_contribution.cpp
  shot/constant_force_contribution.cpp
  shot/shot_model_builder.cpp
  shot/shot_model.cpp
  shot/diagnostics.cpp
  output/launch_parameters.cpp
  output/contact_onsets.cpp
  output/barrel_channels.cpp
  output/barrel_snapshot.cpp
  output/recorder.cpp
  output/vtk_snapshot.cpp
  output/launch_scale.cpp
  output/run_summary.cpp
  output/case_run.cpp
  energy/energy_audit_system.cpp
  energy/energy_balance.cpp
  analysis/modal.cpp
  sensitivity/case_parameters.cpp
  sensitivity/launch_sensitivity.cpp
  sensitivity/sensitivity_outputs.cpp
  sensitivity/tangent_models.cpp
  sensitivity/band_clearance_derivative.cpp
  sensitivity/band_offset_derivative.cpp
  sensitivity/started_tangent_system.cpp
  sensitivity/bow_tangent.cpp
)
add_library(shotdyn::models ALIAS shotdyn_models)
target_link_libraries(shotdyn_models
  PUBLIC shotdyn::core
  PRIVATE nlohmann_json::nlohmann_json shotdyn_warnings)
# The static droop (models/barrel/barrel_model.cpp) factors with KLU directly; the library
# alone, so the models' compile flags stay those of the other targets (<suitesparse/klu.h>).
target_link_libraries(shotdyn_models PRIVATE klu)
