// V2 rigid-versus-flexible check (paper section 3, Figs 4-7). See rigid_flexible.toml.
//
// Runs the same two-piece round as a rigid shot (run.shot_model = "rigid": one 6-DOF body
// with the flexible model's mass, CG and inertias, loaded by the same band, pressure and
// gravity code) and as a flexible shot with its moduli (E, G and the sabot-penetrator
// interface stiffnesses) multiplied by factors up to 100, as the paper raised them.
//
// Checks:
//  1. E x 100 reproduces the rigid shot's pitch, yaw and bounce-velocity (y, z) histories
//     within 2 % of each history's peak magnitude over the in-bore time (the limit);
//  2. the real-E shot visibly differs: at least one of those histories departs from the
//     rigid one by more than 10 % of its peak;
//  3. (the E-factor study) the departure from the rigid shot shrinks as E grows: it is
//     smaller at E x 100 than at E x 10, and at E x 10 than at E x 1;
//  4. all three shots leave the bore with the same velocity within 0.5 % (the axial motion
//     is rigid to within the small band-friction differences).
// Writes history_<name>.csv (launch parameters against time) and factors.csv.

#include <algorithm>
#include <cstdio>

#include "validation/common/harness.h"
#include "validation/common/rigid_flexible.h"

using namespace shotdyn;
using namespace shotdyn::validation;

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "rigid_flexible/rigid_flexible.toml");
  const double interval_s = 1e-5;  // 500 samples over the ~5 ms in bore
  const std::vector<double> factors =
      args.quick ? std::vector<double>{0.0, 1.0, 10.0, 100.0} : std::vector<double>{0.0, 1, 2, 5, 10, 20, 50, 100};
  std::vector<FiredRun> runs;
  for (double f : factors) runs.push_back(PlannedRun(base, f));
  FireAll(runs, interval_s);

  Report report("V2 rigid vs flexible shot");
  for (const FiredRun& r : runs) report.CheckTrue(r.name + " runs to shot exit", r.ok, r.name);
  ReportEnergyAudits(report, runs);
  WriteHistories(args.out_dir, runs);
  const FiredRun& rigid = runs[0];
  auto by_factor = [&](double f) -> const FiredRun& {
    for (const FiredRun& r : runs)
      if (r.factor == f) return r;
    return runs[0];
  };
  const std::vector<std::string> quantities = {"pitch_rad", "yaw_rad", "bounce_velocity_y_m_s", "bounce_velocity_z_m_s"};
  std::vector<std::vector<double>> table;
  for (const FiredRun& r : runs) {
    if (r.factor == 0.0) continue;
    std::vector<double> row{r.factor};
    for (const auto& q : quantities) row.push_back(Departure(rigid, r, q));
    table.push_back(row);
  }
  WriteCsv(args.out_dir + "/factors.csv",
           {"E_factor", "pitch_departure", "yaw_departure", "bounce_velocity_y_departure", "bounce_velocity_z_departure"},
           table);
  if (!rigid.ok) return report.Finish();

  // 1. E x 100 against the rigid shot: 2 % of each history's peak (the limit).
  const FiredRun& stiff = by_factor(100.0);
  for (const auto& q : quantities) report.CheckLess("E x100 departure from rigid, " + q, Departure(rigid, stiff, q), 0.02, "of peak");
  // 2. The real shot visibly differs: more than 10 % of the peak in at least one history.
  const FiredRun& real = by_factor(1.0);
  double real_worst = 0.0;
  for (const auto& q : quantities) real_worst = std::max(real_worst, Departure(rigid, real, q));
  report.CheckAtLeast("real-E departure from rigid (largest of the four)", real_worst, 0.10, "of peak");
  // 3. Convergence with the modulus factor (largest departure of the four histories).
  auto worst_of = [&](const FiredRun& r) {
    double w = 0.0;
    for (const auto& q : quantities) w = std::max(w, Departure(rigid, r, q));
    return w;
  };
  const double w1 = worst_of(real), w10 = worst_of(by_factor(10.0)), w100 = worst_of(stiff);
  std::printf("  largest departure from rigid: E x1 %.4f, E x10 %.4f, E x100 %.4f\n", w1, w10, w100);
  report.CheckTrue("departure shrinks with the modulus (x1 > x10 > x100)", w1 > w10 && w10 > w100,
                   std::to_string(w1) + " > " + std::to_string(w10) + " > " + std::to_string(w100));
  // 4. Same muzzle velocity: the bands' friction is the only axial difference between the
  // models (normal forces differ by the flexing), worth well under 0.5 % of 1600 m/s.
  report.Check("E x1 muzzle velocity vs rigid", real.exit_velocity_m_s, rigid.exit_velocity_m_s, 0.005, "m/s");
  report.Check("E x100 muzzle velocity vs rigid", stiff.exit_velocity_m_s, rigid.exit_velocity_m_s, 0.005, "m/s");
  return report.Finish();
}
