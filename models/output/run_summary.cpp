#include "models/output/run_summary.h"

#include "models/barrel/muzzle_motion.h"

#include <nlohmann/json.hpp>

namespace shotdyn {
namespace {

using nlohmann::json;

json SummaryJson(const SolverSummary& s) {
  return {{"solver", s.solver},
          {"status", ToString(s.reason)},
          {"message", s.message},
          {"t_reached_s", s.t_reached_s},
          {"steps", s.steps},
          {"residual_evaluations", s.residual_evaluations},
          {"jacobian_evaluations", s.jacobian_evaluations},
          {"linear_setups", s.linear_setups},
          {"newton_iterations", s.newton_iterations},
          {"error_test_failures", s.error_test_failures},
          {"convergence_failures", s.convergence_failures},
          {"order_last", s.order_last},
          {"step_last_s", s.step_last_s}};
}

json InputsJson(const CaseSpec& spec, const ShotModel& model) {
  json parts = json::array();
  for (size_t i = 0; i < model.Parts().size(); ++i) {
    const PartMesh& p = model.Parts()[i];
    const PartSpec& ps = spec.parts[i];
    parts.push_back({{"name", p.name},
                     {"elements", p.ElementCount()},
                     {"length_m", p.length_m},
                     {"mass_kg", p.TotalMass_kg()},
                     {"E_pa", ps.material.youngs_modulus_pa},
                     {"G_pa", ps.material.shear_modulus_pa},
                     {"rho_kg_m3", ps.material.density_kg_m3}});
  }
  const SolverOptions& o = spec.solver;
  json inputs = {{"source", spec.source},
               {"title", spec.title},
               {"t_end_s", spec.run.t_end_s},
               {"solver", spec.run.solver},
               {"solver_options",
                {{"rtol", o.rtol},
                 {"atol_position_m", o.atol_position_m},
                 {"atol_velocity_m_s", o.atol_velocity_m_s},
                 {"atol_orientation", o.atol_orientation},
                 {"atol_angular_velocity_rad_s", o.atol_angular_velocity_rad_s},
                 {"max_order", o.max_order},
                 {"max_step_s", o.max_step_s},
                 {"fixed_step_s", o.fixed_step_s},  // genalpha's accuracy setting
                 {"newton_tolerance", o.newton_tolerance},
                 {"atol_multiplier", o.atol_multiplier},
                 {"jacobian_max_turn_rad", o.jacobian_max_turn_rad},
                 {"newton_min_iterations", o.newton_min_iterations},
                 {"linear_solver", ToString(o.newton_linear_solver)},
                 {"max_steps", o.max_steps},
                 {"max_wall_time_s", o.max_wall_time_s}}},
               {"initial_spin_rate_rad_s", spec.initial.spin_rate_rad_s},
               {"parts", parts},
               {"pins", spec.pins.size()},
               {"spin_drives", spec.drives.size()},
               {"dae_size", model.Size()},
               {"multipliers", model.MultiplierCount()},
               {"jacobian_nonzeros", model.JacobianPattern().NonZeros()}};
  // The barrel's mesh and material: a muzzle value at exit is a result with its mesh.
  if (spec.barrel.present)
    inputs["barrel"] = {{"elements", spec.barrel.elements},
                        {"E_pa", spec.barrel.material.youngs_modulus_pa},
                        {"rho_kg_m3", spec.barrel.material.density_kg_m3}};
  return inputs;
}

json ResultsJson(const RunResults& r) {
  json nodes = json::array();
  for (const NodeResult& n : r.nodes)
    nodes.push_back({{"node", n.label},
                     {"max_radial_offset_m", n.max_radial_offset_m},
                     {"final_y_m", n.final_y_m},
                     {"final_z_m", n.final_z_m}});
  return {{"t_final_s", r.t_final_s},
          {"outputs", r.outputs},
          {"energy_initial_j", r.initial.TotalEnergy_j()},
          {"energy_final_j", r.final.TotalEnergy_j()},
          {"max_energy_error_rel", r.max_energy_error_rel},
          {"angular_momentum_x_initial", r.initial.angular_momentum_G(0)},
          {"angular_momentum_x_final", r.final.angular_momentum_G(0)},
          {"max_angular_momentum_x_error_rel", r.max_angular_momentum_x_error_rel},
          {"max_linear_momentum_error", r.max_linear_momentum_error},
          {"max_quaternion_drift", r.max_quaternion_drift},
          {"spin_rate_initial_rad_s", r.spin_rate_initial_rad_s},
          {"spin_rate_final_rad_s", r.spin_rate_final_rad_s},
          {"spin_rate_min_rad_s", r.spin_rate_min_rad_s},
          {"spin_rate_max_rad_s", r.spin_rate_max_rad_s},
          {"nodes", nodes}};
}

json BalanceJson(const EnergyAuditResults& a, const EnergyBalance& b) {
  json works = json::object(), friction = json::object();
  for (size_t i = 0; i < a.term_names.size() && i < b.work_j.size(); ++i)
    (a.in_balance[i] ? works : friction)[a.term_names[i]] = b.work_j[i];
  return {{"t_s", b.t_s},
          {"kinetic_energy_j", b.kinetic_j},
          {"strain_energy_j", b.strain_j},
          {"work_j", works},
          {"friction_work_j", friction},
          {"total_work_j", b.total_work_j},
          {"abs_work_j", b.work_scale_j},
          {"residual_j", b.residual_j},
          {"residual_rel", b.residual_rel}};
}

/// The energy audit (docs/theory.md §3.5), or null when output.energy_audit is off.
json EnergyAuditJson(const EnergyAuditResults& a) {
  if (!a.enabled) return nullptr;
  json j = {{"balance", "KE + SE - KE0 - SE0 - sum(work_j) = residual_j; residual_rel = |residual_j| / max(abs_work_j, KE0 + SE0); max_residual_rel = max over the run of |residual_j| / that scale at exit (else at the end)"},
            {"initial", BalanceJson(a, a.initial)},
            {"final", BalanceJson(a, a.final)},
            {"max_residual_rel", a.max_residual_rel},
            {"max_residual_j", a.max_residual_j}};
  j["at_exit"] = a.has_exit ? BalanceJson(a, a.at_exit) : json(nullptr);
  return j;
}

json LaunchJson(const ShotModel& model, const RunResults& r) {
  json j;
  j["shot_exited"] = r.shot_exited;
  j["max_bend_in_bore_m"] = r.max_bend_m;
  // Each band's contact onsets in bore: what switches where a launch value is rough in a parameter.
  j["band_contact_onsets"] = json::object();
  for (const BandOnsets& b : r.band_onsets)
    j["band_contact_onsets"][b.band] = {{"count", b.times_s.size()}, {"times_s", b.times_s}};
  if (!r.shot_exited) return j;
  const LaunchState& e = r.at_exit;
  j["at_exit"] = {{"t_s", e.t_s},
                  {"travel_m", e.travel_m},
                  {"axial_velocity_m_s", e.axial_velocity_m_s},
                  {"axial_acceleration_m_s2", e.axial_acceleration_m_s2},
                  {"bounce_y_m", e.bounce_y_m},
                  {"bounce_z_m", e.bounce_z_m},
                  {"bounce_velocity_y_m_s", e.bounce_velocity_y_m_s},
                  {"bounce_velocity_z_m_s", e.bounce_velocity_z_m_s},
                  {"pitch_rad", e.pitch_rad},
                  {"yaw_rad", e.yaw_rad},
                  {"pitch_rate_rad_s", e.pitch_rate_rad_s},
                  {"yaw_rate_rad_s", e.yaw_rate_rad_s},
                  {"pitch_axis_rate_rad_s", e.pitch_axis_rate_rad_s},
                  {"yaw_axis_rate_rad_s", e.yaw_axis_rate_rad_s},
                  {"spin_rate_rad_s", e.spin_rate_rad_s},
                  {"bend_m", e.bend_m}};
  for (size_t p = 0; p < model.Parts().size() && p < e.part_bend_m.size(); ++p)
    j["at_exit"]["bend_by_part_m"][model.Parts()[p].name] = e.part_bend_m[p];
  if (!e.barrel.empty())  // the muzzle's motion and the recoil at shot exit
    for (size_t k = 0; k < MuzzleMotionColumns().size(); ++k) j["at_exit"]["barrel"][MuzzleMotionColumns()[k]] = e.barrel[k];
  return j;
}

}  // namespace

const char* RunStatus(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kSuccess: return "complete";
    case TerminationReason::kWallClockLimit: return "wall_clock_limit";
    case TerminationReason::kInterrupted: return "interrupted";
    default: return "solver_failure";
  }
}

std::string LaunchSummaryJson(const ShotModel& model, const RunResults& results) {
  return LaunchJson(model, results).dump();
}

std::string RunSummaryJson(const CaseSpec& spec, const ShotModel& model, const SolverSummary& summary,
                           const RunResults& results, double total_wall_time_s,
                           const std::string& extra_sections) {
  json doc;
  doc["shotdyn_version"] = "0.1.0";
  doc["complete"] = summary.Succeeded();
  doc["status"] = RunStatus(summary.reason);
  doc["reason"] = summary.Succeeded() ? std::string() : summary.message;
  doc["t_reached_s"] = summary.t_reached_s;
  doc["t_end_s"] = spec.run.t_end_s;
  doc["inputs"] = InputsJson(spec, model);
  doc["solver_summary"] = SummaryJson(summary);
  doc["results"] = ResultsJson(results);
  // A fired round's total energy is not conserved (the gas does work): no drift to report.
  if (model.GetBore()) doc["results"]["max_energy_error_rel"] = nullptr;
  doc["results"]["energy_audit"] = EnergyAuditJson(results.energy_audit);
  doc["launch"] = LaunchJson(model, results);
  // Everything that differs between two runs of the same case is here and only here.
  doc["timing"] = {{"solver_wall_time_s", summary.wall_time_s}, {"total_wall_time_s", total_wall_time_s}};
  if (!extra_sections.empty()) {
    const json extra = json::parse(extra_sections);  // named: items() refers to it
    for (const auto& [key, value] : extra.items()) doc[key] = value;
  }
  return doc.dump(2) + "\n";
}

}  // namespace shotdyn
