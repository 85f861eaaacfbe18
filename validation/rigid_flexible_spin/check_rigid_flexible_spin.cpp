// V2 with spin: rigid versus flexible spinning shot (paper section 3, Figs 4-7). See
// rigid_flexible_spin.toml for the round.
//
// The paper compares its spinning flexible shot with a spinning rigid shot to confirm that
// "the gyroscopic torques were included correctly" with the band and pressure forces. Here
// the rigid shot is run.shot_model = "rigid" (one 6-DOF body with the flexible model's mass,
// CG and inertias, loaded by the same band, rifling, pressure and gravity code) and the
// flexible shot has E, G (and interface stiffnesses) raised by factors up to 100.
//
// What the comparison proves. In the flexible model the shot's gyroscopic moment is the sum
// of each node's ω × I_node ω, coupled through the beam elements; the axial inertia, which
// carries the spin's I_a p, sits entirely in those nodal terms. The rigid shot evaluates one
// ω × I ω with the fused inertia. A stiff flexible shot reproduces the rigid one only if the
// nodal terms, the elements and the loads acting at their true stations together add up to
// the rigid body's Euler equations. Both use the same line of code for ω × I ω, so a sign
// error common to both would pass here: the absolute reference for that is validation/gyro
// (torque-free coning) and validation/precession (steady precession M/(I_a p), nutation).
//
// Checks:
//  1. the shot spins at exit as the rifling demands: p = 2π v / (twist · calibre) within 1 %
//     (the engraved band's torsional compliance and the twist's change over the band width
//     are well below that), and p > 2π · 500 rad/s (hundreds of rev/s);
//  2. E x 100 reproduces the rigid shot's pitch, yaw, pitch and yaw rates (H/I) and bounce
//     velocities (y, z) within 2 % of each history's peak over the in-bore time (the issue);
//  3. the largest departure falls with every rise of the modulus factor (1, 100 quick;
//     1, 2, 5, 10, 20, 50, 100 full);
//  4. sensitivity: the E x 100 shot with its nodal gyroscopic term sign-flipped, or removed
//     (RunSpec::test_only_gyroscopic_factor = -1, 0; the rigid shot kept correct), departs
//     from the rigid shot by at least 10 (flipped) and 5 (removed) times the 2 % limit in its
//     largest history;
//  5. the same muzzle velocity within 0.5 % (axial motion is rigid to within band friction).
// Measured (full; quick gives the same rows for E x 1, x 100 and the variants): E x 100
// departs at most 0.52 % (yaw), E x 1 73 %; gyroscopics flipped 26.8 % (13 x the limit),
// removed 14.2 % (7 x); the rigid shot with its own term flipped moves by 1.2-3.6 x the peaks.
// Spin at exit 7273 rad/s (1157 rev/s), twist 7277 rad/s. Table: docs/firing.md section 9.
// Writes history_<name>.csv (launch parameters against time) and factors.csv.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "validation/common/harness.h"
#include "validation/common/rigid_flexible.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

const std::vector<std::string> kQuantities = {"pitch_rad",      "yaw_rad",
                                              "pitch_rate_rad_s", "yaw_rate_rad_s",
                                              "bounce_velocity_y_m_s", "bounce_velocity_z_m_s"};

FiredRun GyroVariant(const CaseSpec& base, double modulus_factor, double gyro_factor, const char* name) {
  FiredRun r = PlannedRun(base, modulus_factor);
  r.spec.run.test_only_gyroscopic_factor = gyro_factor;
  r.name = name;
  r.factor = -1.0;  // not part of the E-factor study
  return r;
}

double Worst(const FiredRun& rigid, const FiredRun& r) {
  double w = 0.0;
  for (const auto& q : kQuantities) w = std::max(w, Departure(rigid, r, q));
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "rigid_flexible_spin/rigid_flexible_spin.toml");
  const double interval_s = 5e-6;  // ~600 samples over the ~3 ms in bore
  const std::vector<double> factors =
      args.quick ? std::vector<double>{0.0, 1.0, 100.0} : std::vector<double>{0.0, 1, 2, 5, 10, 20, 50, 100};
  std::vector<FiredRun> runs;
  for (double f : factors) runs.push_back(PlannedRun(base, f));
  runs.push_back(GyroVariant(base, 100.0, -1.0, "E_x100_gyro_flipped"));
  runs.push_back(GyroVariant(base, 100.0, 0.0, "E_x100_gyro_removed"));
  if (!args.quick) runs.push_back(GyroVariant(base, 0.0, -1.0, "rigid_gyro_flipped"));
  FireAll(runs, interval_s);

  Report report("V2 spinning rigid vs flexible shot");
  for (const FiredRun& r : runs) report.CheckTrue(r.name + " runs to shot exit", r.ok, r.name);
  ReportEnergyAudits(report, runs);
  WriteHistories(args.out_dir, runs);
  const FiredRun& rigid = runs[0];
  if (!rigid.ok) return report.Finish();
  auto named = [&](const std::string& n) -> const FiredRun& {
    for (const FiredRun& r : runs)
      if (r.name == n) return r;
    return runs[0];
  };

  std::vector<std::string> header{"E_factor"};
  for (const auto& q : kQuantities) header.push_back(q);  // each column: departure of that history
  std::vector<std::vector<double>> table;
  std::printf("  departure from rigid, %% of peak:");
  for (const auto& q : kQuantities) std::printf(" %s", q.c_str());
  std::printf("\n");
  for (const FiredRun& r : runs) {
    if (&r == &rigid) continue;
    std::vector<double> row{r.factor};
    std::printf("  %-20s", r.name.c_str());
    for (const auto& q : kQuantities) {
      row.push_back(Departure(rigid, r, q));
      std::printf(" %8.3f", 100 * row.back());
    }
    std::printf("\n");
    if (r.factor > 0) table.push_back(row);
  }
  WriteCsv(args.out_dir + "/factors.csv", header, table);

  // 1. Spin at exit against the twist at the muzzle.
  const auto column = [&](const std::string& c) {
    return static_cast<size_t>(std::find(rigid.columns.begin(), rigid.columns.end(), c) - rigid.columns.begin());
  };
  const double p_exit = rigid.rows.back()[column("spin_rate_rad_s")];
  const double p_twist = 2 * std::numbers::pi * rigid.exit_velocity_m_s / (base.rifling.twist_calibres * 2 * base.bore.radius_m);
  report.Check("rigid spin at exit vs 2 pi v / (twist calibre)", p_exit, p_twist, 0.01, "rad/s");
  report.CheckAtLeast("rigid spin at exit", p_exit / (2 * std::numbers::pi), 500.0, "rev/s");

  // 2. E x 100 against the rigid shot: 2 % of each history's peak (the limit).
  const FiredRun& stiff = named("E_x100");
  for (const auto& q : kQuantities)
    report.CheckLess("E x100 departure from rigid, " + q, Departure(rigid, stiff, q), 0.02, "of peak");
  // 3. Convergence with the modulus factor.
  const FiredRun& real = named("E_x1");
  std::string falls;
  bool monotone = true;
  double previous = 2.0;  // above any departure of the E-factor study
  for (const FiredRun& r : runs) {
    if (r.factor <= 0) continue;
    const double w = Worst(rigid, r);
    monotone = monotone && w < previous;
    previous = w;
    falls += (falls.empty() ? "" : " > ") + std::to_string(w);
  }
  report.CheckTrue("largest departure falls with every rise of the modulus factor", monotone, falls);
  // 4. Sensitivity: wrong nodal gyroscopics on the stiff flexible shot must fail the 2 % limit
  // widely. Flipped doubles the gyroscopic coupling's error relative to removed, so it gets the
  // larger bound: at least 10 x the limit flipped, 5 x removed (measured 13 x and 7 x).
  const std::pair<const char*, double> wrong[] = {{"E_x100_gyro_flipped", 10.0}, {"E_x100_gyro_removed", 5.0}};
  for (const auto& [n, times] : wrong)
    report.CheckAtLeast(std::string(n) + " largest departure from rigid / 2 % limit", Worst(rigid, named(n)) / 0.02,
                        times, "x");
  // 5. Same muzzle velocity.
  report.Check("E x100 muzzle velocity vs rigid", stiff.exit_velocity_m_s, rigid.exit_velocity_m_s, 0.005, "m/s");
  report.Check("E x1 muzzle velocity vs rigid", real.exit_velocity_m_s, rigid.exit_velocity_m_s, 0.005, "m/s");
  return report.Finish();
}
