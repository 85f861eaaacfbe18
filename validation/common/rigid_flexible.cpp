#include "validation/common/rigid_flexible.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

#include "models/energy/energy_audit_system.h"
#include "models/energy/energy_balance.h"
#include "models/output/launch_parameters.h"
#include "models/shot/shot_model.h"
#include "validation/common/harness.h"

namespace shotdyn::validation {

CaseSpec StiffenedVariant(CaseSpec c, double factor) {
  if (factor == 0.0) {
    c.run.shot_model = RunSpec::ShotModel::kRigid;
    return c;
  }
  for (PartSpec& p : c.parts) {
    p.material.youngs_modulus_pa *= factor;
    p.material.shear_modulus_pa *= factor;
  }
  for (InterfaceSpec& i : c.interfaces) {
    i.radial_stiffness *= factor;
    i.axial_stiffness *= factor;
    i.torsional_stiffness *= factor;
  }
  return c;
}

FiredRun PlannedRun(const CaseSpec& base, double factor) {
  FiredRun r;
  r.factor = factor;
  r.spec = StiffenedVariant(base, factor);
  char name[32];
  std::snprintf(name, sizeof name, factor == 0 ? "rigid" : "E_x%g", factor);
  r.name = name;
  return r;
}

void FireToExit(FiredRun& run, double interval_s) {
  const ShotModel model(run.spec);
  const LaunchParameters launch(model);
  run.columns = launch.Columns();
  const double muzzle = model.GetBore()->MuzzleX_m();
  bool exited = false;
  std::unique_ptr<EnergyAuditSystem> audit;
  std::unique_ptr<EnergyAuditLog> audit_log;
  if (run.spec.output.energy_audit) {
    audit = std::make_unique<EnergyAuditSystem>(model);
    audit_log = std::make_unique<EnergyAuditLog>(*audit, "");
  }
  const auto n = static_cast<size_t>(model.Size());
  const DaeSystem& system = audit ? static_cast<const DaeSystem&>(*audit) : model;
  const SolverSummary s = Simulate(run.spec, system, interval_s, [&](double t, std::span<const double> y) {
    if (exited) return;
    if (audit_log) audit_log->Observe(t, y);
    const LaunchState ls = launch.Compute(t, y.first(n), {});
    run.rows.push_back(launch.Values(ls));
    if (ls.base_x_m >= muzzle) {
      exited = true;
      run.exit_t_s = t;
      run.exit_velocity_m_s = ls.axial_velocity_m_s;
    }
  });
  if (audit_log) {
    const EnergyAuditResults a = audit_log->Finish(exited ? std::optional<double>(run.exit_t_s) : std::nullopt);
    run.energy_residual_rel = a.max_residual_rel;
    run.energy_residual_at_exit_rel = a.has_exit ? a.at_exit.residual_rel : a.final.residual_rel;
  }
  run.steps = s.steps;
  run.wall_s = s.wall_time_s;
  run.ok = s.Succeeded() && exited;
}

void FireAll(std::vector<FiredRun>& runs, double interval_s) {
  std::vector<std::function<void()>> jobs;
  for (FiredRun& r : runs) jobs.push_back([&r, interval_s] { FireToExit(r, interval_s); });
  RunParallel(std::move(jobs));
}

namespace {
size_t Column(const FiredRun& r, const std::string& name) {
  return static_cast<size_t>(std::find(r.columns.begin(), r.columns.end(), name) - r.columns.begin());
}
}  // namespace

double Departure(const FiredRun& ref, const FiredRun& other, const std::string& quantity) {
  const size_t ca = Column(ref, quantity), cb = Column(other, quantity);
  double peak = 0.0, worst = 0.0;
  for (size_t i = 0; i < ref.rows.size() && i < other.rows.size(); ++i) {
    if (ref.rows[i][0] > ref.exit_t_s) break;
    peak = std::max(peak, std::abs(ref.rows[i][ca]));
    worst = std::max(worst, std::abs(ref.rows[i][ca] - other.rows[i][cb]));
  }
  return peak > 0 ? worst / peak : 0.0;
}

void ReportEnergyAudits(Report& report, const std::vector<FiredRun>& runs) {
  // The bound: the balance closes within 1e-4 of the total work done.
  for (const FiredRun& r : runs) {
    if (r.energy_residual_rel < 0.0) continue;
    report.CheckLess(r.name + " energy balance residual at exit / total work", r.energy_residual_at_exit_rel, 1e-4, "");
    report.CheckLess(r.name + " energy balance residual, max over the run / total work", r.energy_residual_rel, 1e-4, "");
  }
}

void WriteHistories(const std::string& out_dir, const std::vector<FiredRun>& runs) {
  for (const FiredRun& r : runs) {
    std::printf("  %-10s exit t = %.4f ms, v = %.2f m/s, %ld steps, %.2f s wall\n", r.name.c_str(), 1e3 * r.exit_t_s,
                r.exit_velocity_m_s, r.steps, r.wall_s);
    WriteCsv(out_dir + "/history_" + r.name + ".csv", r.columns, r.rows);
  }
}

}  // namespace shotdyn::validation
