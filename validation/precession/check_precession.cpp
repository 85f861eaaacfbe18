// Precession and nutation check. See precession.toml for what it shows.
//
// Expected rates, from rigid-body gyroscope theory (independent of the code): a symmetric
// body with axial and transverse inertias I_a, I_t about its CG, spinning at p about its
// axis e, has H = I_a p e + I_t ω⊥ with ω⊥ = e × ė. For small tilts write the axis's
// transverse position as ξ = e_y + i e_z; then ω⊥ ↔ i ξ̇ and dH/dt = M (constant, along
// y_G) reads I_t i ξ̈ + I_a p ξ̇ = M. Starting with the axis at rest (ξ̇(0) = 0):
//   ξ̇ = c (1 − e^{i ω_n t}),   c = M / (I_a p),   ω_n = I_a p / I_t,
// so pitch θ ≈ e_y = c t − (c/ω_n) sin ω_n t and yaw ψ ≈ −e_z = (c/ω_n)(1 − cos ω_n t):
// the axis precesses towards +y at c, and nutates at ω_n in the sense of the spin.
//
// Measured: the yaw axis rate ψ̇ = c sin ω_n t (launch parameters' fitted-line rate) crosses
// zero every π/ω_n, so the mean spacing of its zero crossings gives ω_n, and since θ = c t
// exactly at those instants, the pitch change between the first and last crossing over their
// time gives c, with no fit of the oscillation.
//
// Approximations and their sizes (the 1 % tolerance is several times their sum):
//  - small angles: the moment is space-fixed, so H = H0 + M t turns by atan(M t / H0); its
//    rate falls as 1/(1 + (c t)²): ≤ 4e-4 at the full 0.1 s (c t = 0.02), 4e-5 quick;
//  - the spin grows by the moment's axial component M e_x ≈ M θ: Δp/p = (c t)²/2 ≤ 2e-4;
//  - nutation at |H|/I_t rather than I_a p / I_t: (I_t c / (I_a p))² ~ 1e-7;
//  - the lumped mesh: I_a exact, I_t = m L²/12 (1 + 2/N²) + m d²/16: +0.10 % at 40
//    elements, so ω_n −0.10 % (the rigid shot has the same lumped inertia);
//  - elastic deflection of the E×100 rod (moment 0.4 N m on EI = 1.3e7 N m²: ~1e-8 strain)
//    and the integration error at rtol 1e-8. The latter dominates on the flexible rod: its
//    angular momentum H_y = M t falls 0.20 % short at 0.03 s (0.008 % at rtol 1e-10, measured
//    with `shotdyn run precession.toml --set solver.rtol=1e-10`), and its precession rate with it.
// Measured (full / quick): rigid precession −0.016 % / −0.003 %, nutation −0.092 % / −0.098 %
// (the lumped I_t); flexible precession −0.22 % / −0.21 %, nutation −0.064 % / −0.075 %.
// Also shown: the paper's pitch rate H_z/I_zz stays 0 (dH_z/dt = 0) while the axis pitches at
// c, and its yaw rate H_y/I_yy grows as M t / I_t while the axis yaw rate averages 0.
//
// Writes history_flexible.csv and history_rigid.csv (t, pitch, yaw, axis rates, H/I rates).

#include <cmath>
#include <cstdio>
#include <numbers>

#include "models/output/launch_parameters.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

struct Row {
  double t, pitch, yaw, pitch_axis_rate, yaw_axis_rate, pitch_rate_hi, yaw_rate_hi, spin;
};

struct Run {
  std::string name;
  CaseSpec spec;
  std::vector<Row> rows;
  SolverSummary summary;
};

/// Zero crossings of the yaw axis rate, linearly interpolated, counted only after the rate
/// has reached 30 % of its largest magnitude since the previous one (so that small elastic
/// ripples around a crossing cannot count twice).
std::vector<double> Crossings(const std::vector<Row>& rows, std::vector<double>& pitch_at) {
  double peak = 0;
  for (const Row& r : rows) peak = std::max(peak, std::abs(r.yaw_axis_rate));
  std::vector<double> t;
  bool armed = false;
  for (size_t i = 1; i < rows.size(); ++i) {
    const Row &a = rows[i - 1], &b = rows[i];
    if (std::abs(a.yaw_axis_rate) > 0.3 * peak) armed = true;
    if (armed && a.yaw_axis_rate * b.yaw_axis_rate < 0) {
      const double f = a.yaw_axis_rate / (a.yaw_axis_rate - b.yaw_axis_rate);
      t.push_back(a.t + f * (b.t - a.t));
      pitch_at.push_back(a.pitch + f * (b.pitch - a.pitch));
      armed = false;
    }
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  CaseSpec flexible = LoadCase(args, "precession/precession.toml");
  if (args.quick) flexible.run.t_end_s = 0.03;
  const int n_el = flexible.parts[0].elements;
  // Continuous solid cylinder, from the geometry, and its lumped mesh's I_t.
  const SolidCylinder rod = SolidCylinderOf(flexible.parts[0]);
  const double mass = rod.mass_kg, i_a = rod.axial_kg_m2, i_t = rod.transverse_kg_m2;
  const double i_t_lumped = rod.transverse_lumped_kg_m2;
  const double spin = flexible.initial.spin_rate_rad_s;
  const double moment = flexible.forces.at(0).my_n_m;
  const double c_ref = moment / (i_a * spin), w_n_ref = i_a * spin / i_t;
  std::printf("m = %.5f kg, I_a = %.6e, I_t = %.6e kg m^2 (lumped %d el: %+.3f %%), p = %.1f rad/s, M = %.3g N m\n",
              mass, i_a, i_t, n_el, 100 * (i_t_lumped / i_t - 1), spin, moment);
  std::printf("expected: precession c = M/(I_a p) = %.6f rad/s, nutation w_n = I_a p/I_t = %.4f rad/s "
              "(period %.4f ms), nutation radius c/w_n = %.3g rad\n",
              c_ref, w_n_ref, 2e3 * std::numbers::pi / w_n_ref, c_ref / w_n_ref);

  std::vector<Run> runs(2);
  runs[0].name = "flexible";
  runs[0].spec = flexible;
  runs[1].name = "rigid";
  runs[1].spec = flexible;
  runs[1].spec.run.shot_model = RunSpec::ShotModel::kRigid;
  std::vector<std::function<void()>> jobs;
  for (Run& run : runs)
    jobs.emplace_back([&run] {
      const ShotModel model(run.spec);
      const LaunchParameters launch(model);
      run.summary = Simulate(run.spec, model, run.spec.output.interval_s, [&](double t, std::span<const double> y) {
        const LaunchState s = launch.Compute(t, y, {});
        run.rows.push_back({t, s.pitch_rad, s.yaw_rad, s.pitch_axis_rate_rad_s, s.yaw_axis_rate_rad_s,
                            s.pitch_rate_rad_s, s.yaw_rate_rad_s, s.spin_rate_rad_s});
      });
    });
  RunParallel(std::move(jobs));

  Report report("precession");
  for (const Run& run : runs) {
    std::vector<std::vector<double>> rows;
    for (const Row& r : run.rows)
      rows.push_back({r.t, r.pitch, r.yaw, r.pitch_axis_rate, r.yaw_axis_rate, r.pitch_rate_hi, r.yaw_rate_hi, r.spin});
    WriteCsv(args.out_dir + "/history_" + run.name + ".csv",
             {"t", "pitch_rad", "yaw_rad", "pitch_axis_rate_rad_s", "yaw_axis_rate_rad_s", "pitch_rate_rad_s",
              "yaw_rate_rad_s", "spin_rate_rad_s"},
             rows);
    std::printf("%s: %ld steps, %.1f s wall\n", run.name.c_str(), run.summary.steps, run.summary.wall_time_s);
    report.CheckTrue(run.name + ": run finished", run.summary.Succeeded(), run.summary.message);
    std::vector<double> pitch_at;
    const std::vector<double> t = Crossings(run.rows, pitch_at);
    if (t.size() < 3) {
      report.CheckTrue(run.name + ": at least 3 zero crossings of the yaw axis rate", false,
                       std::to_string(t.size()) + " found");
      continue;
    }
    const double span = t.back() - t.front();
    const double w_n = std::numbers::pi * static_cast<double>(t.size() - 1) / span;
    const double c = (pitch_at.back() - pitch_at.front()) / span;
    std::printf("%s: %zu crossings over %.4f s: nutation %.4f rad/s (%+.3f %%), precession %.6f rad/s (%+.3f %%)\n",
                run.name.c_str(), t.size(), span, w_n, 100 * (w_n / w_n_ref - 1), c, 100 * (c / c_ref - 1));
    // 1 %: the limit; the known departures above sum to < 0.2 %.
    report.Check(run.name + ": precession rate towards +y (pitch), M/(I_a p)", c, c_ref, 0.01, "rad/s");
    report.Check(run.name + ": nutation rate, I_a p / I_t", w_n, w_n_ref, 0.01, "rad/s");
    // The paper's H/I rates against the axis rates (docs/firing.md §8). H_z is conserved at 0
    // by the model (M has no z component, the elements and damping no net moment), so its
    // pitch rate is only integration error, against an axis pitching at c on average.
    double max_pitch_hi = 0;
    for (const Row& r : run.rows) max_pitch_hi = std::max(max_pitch_hi, std::abs(r.pitch_rate_hi));
    std::printf("%s: paper's pitch rate H_z/I_zz at most %.3g rad/s; yaw rate H_y/I_yy at the end %.5f rad/s "
                "(M t/I_t = %.5f)\n",
                run.name.c_str(), max_pitch_hi, run.rows.back().yaw_rate_hi, moment * run.rows.back().t / i_t);
    // 5e-2 c: enough to show that the two definitions differ by the whole rate. H_z's drift is
    // integration error: measured on the flexible rod 5e-4 rad/s (0.25 % of c) quick and
    // 2.1e-3 rad/s (1 %) full at rtol 1e-8; at rtol 1e-10 H_z fell 14x (9e-7 -> 6e-8 N m s at
    // 0.03 s). The rigid shot: 1e-6 rad/s.
    report.CheckLess(run.name + ": |H_z/I_zz| (the paper's pitch rate) while the axis pitches at c", max_pitch_hi,
                     5e-2 * c_ref, "rad/s");
    // H_y = M t exactly; I_yy = I_t to 1e-4 at these tilts, lumped I_t +0.1 %: 1 %.
    report.Check(run.name + ": H_y/I_yy (the paper's yaw rate) at the end = M t / I_t", run.rows.back().yaw_rate_hi,
                 moment * run.rows.back().t / i_t, 0.01, "rad/s");
  }
  return report.Finish();
}
