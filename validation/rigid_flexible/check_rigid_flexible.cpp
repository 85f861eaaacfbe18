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
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>

#include "models/output/launch_parameters.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

struct Run {
  std::string name;
  double factor = 1.0;  // 0 = rigid
  std::vector<std::vector<double>> rows;  // launch values per output
  std::vector<std::string> columns;
  double exit_t_s = 0.0, exit_velocity_m_s = 0.0;
  long steps = 0;
  double wall_s = 0.0;
  bool ok = false;
};

CaseSpec Variant(CaseSpec c, double factor) {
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

void RunOne(const CaseSpec& base, Run& run, double interval_s) {
  const CaseSpec c = Variant(base, run.factor);
  const ShotModel model(c);
  const LaunchParameters launch(model);
  run.columns = launch.Columns();
  const double muzzle = model.GetBore()->MuzzleX_m();
  bool exited = false;
  const SolverSummary s = Simulate(c, model, interval_s, [&](double t, std::span<const double> y) {
    if (exited) return;
    const LaunchState ls = launch.Compute(t, y, {});
    run.rows.push_back(launch.Values(ls));
    if (ls.base_x_m >= muzzle) {
      exited = true;
      run.exit_t_s = t;
      run.exit_velocity_m_s = ls.axial_velocity_m_s;
    }
  });
  run.steps = s.steps;
  run.wall_s = s.wall_time_s;
  run.ok = s.Succeeded() && exited;
}

size_t Column(const Run& r, const std::string& name) {
  return static_cast<size_t>(std::find(r.columns.begin(), r.columns.end(), name) - r.columns.begin());
}

/// max_t |a(t) − b(t)| / max_t |a(t)| over the reference run's outputs up to its exit, with b
/// interpolated linearly onto a's times (both share one output grid, so this is exact).
double Departure(const Run& ref, const Run& other, const std::string& quantity) {
  const size_t ca = Column(ref, quantity), cb = Column(other, quantity);
  double peak = 0.0, worst = 0.0;
  for (size_t i = 0; i < ref.rows.size() && i < other.rows.size(); ++i) {
    if (ref.rows[i][0] > ref.exit_t_s) break;
    peak = std::max(peak, std::abs(ref.rows[i][ca]));
    worst = std::max(worst, std::abs(ref.rows[i][ca] - other.rows[i][cb]));
  }
  return peak > 0 ? worst / peak : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "rigid_flexible/rigid_flexible.toml");
  const double interval_s = 1e-5;  // 500 samples over the ~5 ms in bore
  const std::vector<double> factors =
      args.quick ? std::vector<double>{0.0, 1.0, 10.0, 100.0} : std::vector<double>{0.0, 1, 2, 5, 10, 20, 50, 100};
  std::vector<Run> runs(factors.size());
  std::vector<std::function<void()>> jobs;
  for (size_t i = 0; i < factors.size(); ++i) {
    runs[i].factor = factors[i];
    char name[32];
    std::snprintf(name, sizeof name, factors[i] == 0 ? "rigid" : "E_x%g", factors[i]);
    runs[i].name = name;
    jobs.push_back([&, i] { RunOne(base, runs[i], interval_s); });
  }
  RunParallel(std::move(jobs));

  Report report("V2 rigid vs flexible shot");
  for (const Run& r : runs) {
    report.CheckTrue(r.name + " runs to shot exit", r.ok, r.name);
    std::printf("  %-8s exit t = %.4f ms, v = %.2f m/s, %ld steps, %.2f s wall\n", r.name.c_str(), 1e3 * r.exit_t_s,
                r.exit_velocity_m_s, r.steps, r.wall_s);
    WriteCsv(args.out_dir + "/history_" + r.name + ".csv", r.columns, r.rows);
  }
  const Run& rigid = runs[0];
  auto by_factor = [&](double f) -> const Run& {
    for (const Run& r : runs)
      if (r.factor == f) return r;
    return runs[0];
  };
  const std::vector<std::string> quantities = {"pitch_rad", "yaw_rad", "bounce_velocity_y_m_s", "bounce_velocity_z_m_s"};
  std::vector<std::vector<double>> table;
  for (const Run& r : runs) {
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
  const Run& stiff = by_factor(100.0);
  for (const auto& q : quantities) report.CheckLess("E x100 departure from rigid, " + q, Departure(rigid, stiff, q), 0.02, "of peak");
  // 2. The real shot visibly differs: more than 10 % of the peak in at least one history.
  const Run& real = by_factor(1.0);
  double real_worst = 0.0;
  for (const auto& q : quantities) real_worst = std::max(real_worst, Departure(rigid, real, q));
  report.CheckAtLeast("real-E departure from rigid (largest of the four)", real_worst, 0.10, "of peak");
  // 3. Convergence with the modulus factor (largest departure of the four histories).
  auto worst_of = [&](const Run& r) {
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
