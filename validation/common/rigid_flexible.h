#pragma once
// Rigid-versus-flexible comparison shared by the V2 checks (validation/rigid_flexible,
// validation/rigid_flexible_spin): fire a case as the rigid shot (run.shot_model = "rigid")
// and as the flexible shot with its moduli raised, record the launch parameters to shot exit,
// and measure how far each history departs from the rigid one.

#include <string>
#include <vector>

#include "lib/io/case_spec.h"

namespace shotdyn::validation {

/// One fired variant: the launch-parameter rows (LaunchParameters::Values, first column t)
/// recorded every output interval until the shot's base passes the muzzle.
struct FiredRun {
  std::string name;
  double factor = 1.0;  ///< modulus factor; 0 = the rigid shot
  CaseSpec spec;        ///< the case as fired
  std::vector<std::vector<double>> rows;
  std::vector<std::string> columns;
  double exit_t_s = 0.0, exit_velocity_m_s = 0.0;
  /// With output.energy_audit: the largest balance residual over the run and at exit, each
  /// relative to the run's total work Σ|W_k| (models/energy/energy_balance.h); −1 without.
  double energy_residual_rel = -1.0, energy_residual_at_exit_rel = -1.0;
  long steps = 0;
  double wall_s = 0.0;
  bool ok = false;
};

/// The case with E, G and every interface stiffness multiplied by `factor` (the
/// sabot-penetrator contact stiffness comes from the same moduli), or for factor 0 the rigid
/// shot, all parts fused into one body.
[[nodiscard]] CaseSpec StiffenedVariant(CaseSpec c, double factor);

/// A run named "rigid" (factor 0) or "E_x<factor>" of StiffenedVariant(base, factor).
[[nodiscard]] FiredRun PlannedRun(const CaseSpec& base, double factor);

/// Fires run.spec to shot exit, recording every `interval_s`; fills rows, exit and stats.
void FireToExit(FiredRun& run, double interval_s);

/// Fires every run, two at a time.
void FireAll(std::vector<FiredRun>& runs, double interval_s);

/// max_t |ref(t) − other(t)| / max_t |ref(t)| for one launch-parameter column over the
/// reference's outputs up to its exit (both share one output grid, so no interpolation).
[[nodiscard]] double Departure(const FiredRun& ref, const FiredRun& other, const std::string& quantity);

class Report;
/// For every run with the energy audit on: its balance closes within 1e-4 of the total work
/// (the bound), at exit and at every output.
void ReportEnergyAudits(Report& report, const std::vector<FiredRun>& runs);

/// Writes history_<name>.csv for each run into out_dir.
void WriteHistories(const std::string& out_dir, const std::vector<FiredRun>& runs);

}  // namespace shotdyn::validation
