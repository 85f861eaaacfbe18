// Energy balance of the tank gun with its flexible, recoiling barrel (issue 14: "the energy
// audit closes with the barrel included").
//
// What it shows: cases/tank_gun_120mm.toml (the APFSDS round in the 120 mm L44-class barrel,
// its breech, two bearings, recoil system, breech pressure, gravity droop) fired to shot exit
// with the energy audit (models/energy/energy_audit_system.h): the kinetic energy of the shot
// and the barrel plus the strain energy of both, less their initial values, equals the sum of
// the works of every load (pressure on the shot and on the breech, gravity on both, bands on
// the barrel counted on both sides, bearings, recoil system, interface, damping). KE and SE
// are computed from the state; the works are integrated as extra DAE states; so the
// residual KE + SE − KE0 − SE0 − Σ W is integration error and must fall with rtol.
// Reference: the balance (zero). Run at two tolerances, the case's and 10 times tighter (quick:
// coarse meshes, 20 + 6 shot and 20 barrel elements; full: the case's 80 + 24 and 60).
// Result: the residual relative to the largest energy term < 1e-4 (the audit's bound,
// docs/theory.md §7.1) at the case's tolerance and smaller at the tighter one.
//
// Writes energy_rtol_<r>.csv per tolerance: t, the shot's and the barrel's kinetic energy,
// strain energy, each work, the residual and the residual relative to the largest term.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "models/energy/energy_balance.h"
#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"
#include "models/shot/state_access.h"
#include "solvers/solver_factory.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

struct Run {
  double rtol = 0;
  double worst_rel = 0;      ///< max |residual| over the run / the largest term at exit
  double exit_rel = 0;       ///< |residual| at exit / the largest term at exit
  double largest_j = 0;      ///< the largest of |KE − KE0|, |SE − SE0|, |W_k| at exit
  double t_exit_s = 0;
  EnergyBalance at_exit;
  std::vector<std::string> names;
  long steps = 0;
  bool ok = false;
};

double LargestTerm(const EnergyBalance& b, const EnergyBalance& b0) {
  double m = std::max(std::abs(b.kinetic_j - b0.kinetic_j), std::abs(b.strain_j - b0.strain_j));
  for (double w : b.work_j) m = std::max(m, std::abs(w));
  return m;
}

Run Fire(const CaseSpec& c, double rtol, const std::string& csv) {
  const ShotModel model(c);
  const EnergyAuditSystem audit(model);
  EnergyAuditLog log(audit, csv);
  Run run;
  run.rtol = rtol;
  for (const auto& t : audit.Terms()) run.names.push_back(t.name);
  std::vector<double> times;
  for (double t = c.output.interval_s; t < c.run.t_end_s + 0.5 * c.output.interval_s; t += c.output.interval_s)
    times.push_back(std::min(t, c.run.t_end_s));
  const int muzzle = model.BarrelFirstNode() + model.Barrel()->NodeCount() - 1;
  int rear = 0;
  for (int n = 1; n < model.NodeCount(); ++n)
    if (model.Node(n).p0_GN_G(0) < model.Node(rear).p0_GN_G(0)) rear = n;
  auto solver = CreateSolver(c.run.solver, WithRtol(c.solver, rtol));
  std::vector<EnergyBalance> rows;
  const SolverSummary s = Simulate(audit, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
    log.Observe(t, y);
    rows.push_back(ComputeEnergyBalance(audit, t, y, rows.empty() ? nullptr : &rows.front()));
    run.t_exit_s = t;
    return NodeVec3(y, rear, node_offset::kPosition)(0) < NodeVec3(y, muzzle, node_offset::kPosition)(0);
  });
  (void)log.Finish(std::nullopt);
  run.steps = s.steps;
  run.ok = (s.Succeeded() || s.reason == TerminationReason::kStoppedByObserver) && rows.size() > 10;
  if (rows.empty()) return run;
  run.at_exit = rows.back();
  run.largest_j = LargestTerm(rows.back(), rows.front());
  for (const auto& b : rows) run.worst_rel = std::max(run.worst_rel, std::abs(b.residual_j) / run.largest_j);
  run.exit_rel = std::abs(rows.back().residual_j) / run.largest_j;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  CaseSpec c = LoadCase(args, "../cases/tank_gun_120mm.toml");
  if (args.quick) {
    c.parts[0].elements = 20;
    c.parts[1].elements = 6;
    c.barrel.elements = 20;
  }
  Report report("barrel_energy");
  const double rtol = c.solver.rtol;
  std::vector<Run> runs;
  for (double r : {rtol, rtol / 10}) {
    char name[64];
    std::snprintf(name, sizeof name, "/energy_rtol_%.0e.csv", r);
    runs.push_back(Fire(c, r, args.out_dir + name));
    const Run& run = runs.back();
    const EnergyBalance& b = run.at_exit;
    std::printf("barrel_energy rtol %.0e: exit at %.4g ms after %ld steps; KE %.6g J (barrel %.6g J), SE %.6g J, Σ W %.6g J\n",
                r, 1e3 * run.t_exit_s, run.steps, b.kinetic_j, b.barrel_kinetic_j, b.strain_j, b.total_work_j);
    for (size_t i = 0; i < b.work_j.size(); ++i) std::printf("    %-40s %.6g J\n", run.names[i].c_str(), b.work_j[i]);
    std::printf("  residual at exit %.3g J = %.3g of the largest term (%.6g J); worst in bore %.3g\n", b.residual_j,
                run.exit_rel, run.largest_j, run.worst_rel);
    char what[64];
    std::snprintf(what, sizeof what, "rtol %.0e: the shot reaches the muzzle", r);
    report.CheckTrue(what, run.ok, "");
  }
  // The audit's bound (docs/theory.md §7.1: 1e-4 of the energy through the books) at the
  // case's tolerance; the largest term is smaller than Σ|W|, so this is the stricter form.
  report.CheckLess("worst |residual| / largest term, case rtol", runs[0].worst_rel, 1e-4, "");
  // Integration error, not a modelling gap: it falls when rtol does. (A missing or
  // double-counted power would leave a residual independent of rtol.)
  report.CheckLess("worst residual at rtol/10 relative to rtol's", runs[1].worst_rel / runs[0].worst_rel, 0.7, "");
  return report.Finish();
}
