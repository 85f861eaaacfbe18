// V5 conservation check. See conservation.toml for what it shows.
//
// Writes history.csv (t, relative drifts of energy, linear and angular momentum).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "models/shot/diagnostics.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

struct Drift {
  double energy = 0, linear = 0, angular = 0;
  SolverSummary summary;
  std::vector<std::vector<double>> history;
};

Drift Run(const CaseSpec& c, double interval) {
  const ShotModel model(c);
  Drift d;
  bool first = true;
  ShotInvariants inv0;
  double p_scale = 0;
  const double omega = c.initial.spin_rate_rad_s;
  d.summary = Simulate(c, model, interval, [&](double t, std::span<const double> y) {
    const ShotInvariants inv = ComputeInvariants(model, y);
    if (first) {
      inv0 = inv;
      // The linear momentum starts at zero: scale it by m Ω a, the momentum of the mass
      // moving at the bow's transverse speed Ω a (a = bow amplitude).
      p_scale = model.TotalMass_kg() * omega * c.parts[0].bow.amplitude_y_m;
      first = false;
    }
    const double de = std::abs(inv.TotalEnergy_j() - inv0.TotalEnergy_j()) / std::abs(inv0.TotalEnergy_j());
    const double dp = (inv.linear_momentum_G - inv0.linear_momentum_G).norm() / p_scale;
    const double dh = (inv.angular_momentum_G - inv0.angular_momentum_G).norm() / inv0.angular_momentum_G.norm();
    d.energy = std::max(d.energy, de);
    d.linear = std::max(d.linear, dp);
    d.angular = std::max(d.angular, dh);
    d.history.push_back({t, de, dp, dh, inv.TotalEnergy_j(), inv.max_quaternion_drift});
  });
  return d;
}

const std::vector<std::string> kHistoryColumns = {"t", "energy_drift_rel", "linear_momentum_drift_rel",
                                                  "angular_momentum_drift_rel", "energy_j", "max_quaternion_drift"};

void Print(const char* what, const CaseSpec& c, double rev_s, const Drift& d, double wall_s) {
  std::printf("%s: %s, %.0f revolutions (%.3g s), ", what, c.run.solver.c_str(), c.run.t_end_s / rev_s, c.run.t_end_s);
  if (c.run.solver == "genalpha")
    std::printf("h %.3g s, rho_inf %.2g", c.solver.fixed_step_s, c.solver.rho_infinity);
  else
    std::printf("rtol %.1e, max_order %d", c.solver.rtol, c.solver.max_order);
  std::printf(": %ld steps, %ld residuals, %ld Jacobians, %.1f s wall\n", d.summary.steps,
              d.summary.residual_evaluations, d.summary.jacobian_evaluations, wall_s);
  std::printf("%s: max drift: energy %.3e, linear momentum %.3e, angular momentum %.3e\n", what, d.energy, d.linear,
              d.angular);
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  CaseSpec c = LoadCase(args, "conservation/conservation.toml");
  const double omega = c.initial.spin_rate_rad_s, rev_s = 2 * std::numbers::pi / omega;
  // The checked run: generalised-α at ρ∞ = 1 (the implicit midpoint rule), h = 5e-5 s.
  // Measured (this machine): 1000 revolutions, 1e6 steps, 42 s: drifts energy 2.5e-7,
  // linear momentum 1.1e-14, angular momentum 6.0e-9. At h = 1e-4 the energy drift is 9.75e-7
  // after 100 revolutions and 9.77e-7 after 1000 (bounded, not growing), 3.85x the h = 5e-5
  // value (the O(h²) of a second-order symplectic method). The quick (CI) mode runs the
  // first 100 revolutions of the same run (energy 2.5e-7: the bound is reached within the
  // first revolutions, so 100 revolutions test the same 1e-6 goal, not a weaker one).
  const int revolutions = args.quick ? 100 : 1000;
  c.run.t_end_s = revolutions * rev_s;
  const double limit = 1e-6;  // the goal, in both modes
  // Experiment knobs (not used by ctest): CONS_REVS, CONS_ORDER, CONS_RTOL, and CONS_SOLVER,
  // CONS_STEP, CONS_RHO (e.g. genalpha with a fixed step and its spectral radius), CONS_MAX_STEPS.
  if (const char* s = std::getenv("CONS_SOLVER")) c.run.solver = s;
  if (const char* s = std::getenv("CONS_MAX_STEPS")) c.solver.max_steps = std::atol(s);
  if (const char* s = std::getenv("CONS_STEP")) c.solver.fixed_step_s = std::atof(s);
  if (const char* s = std::getenv("CONS_RHO")) c.solver.rho_infinity = std::atof(s);
  if (const char* s = std::getenv("CONS_REVS")) c.run.t_end_s = std::atof(s) * rev_s;
  if (const char* s = std::getenv("CONS_ORDER")) c.solver.max_order = std::atoi(s);
  if (const char* s = std::getenv("CONS_RTOL")) c.solver = WithRtol(c.solver, std::atof(s));
  if (c.solver.fixed_step_s > 0)  // a fixed-step run of 1000 revolutions takes 1e6 steps
    c.solver.max_steps = std::max(c.solver.max_steps, static_cast<long>(2 * c.run.t_end_s / c.solver.fixed_step_s));
  {
    // Spin about the axis through the mass centre: cancel the mass-centre velocity
    // Ω e_x × r_cg that a spin about x_G gives the off-axis (bowed) rod.
    const ShotModel m(c);
    std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size());
    m.InitialState(0.0, y, yp);
    const Vec3<double> cg = ComputeInvariants(m, y).cg_G;
    c.initial.velocity_y_m_s = omega * cg(2);
    c.initial.velocity_z_m_s = -omega * cg(1);
  }
  Report report("conservation");
  auto t0 = std::chrono::steady_clock::now();
  const Drift d = Run(c, c.output.interval_s);
  Print("checked", c, rev_s, d, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  WriteCsv(args.out_dir + "/history.csv",
           kHistoryColumns,
           d.history);

  // Contrast, reported and plotted but not checked: IDA's BDF2 at a tight tolerance, whose
  // energy error grows steadily with time (measured: rtol 1e-10, 100 revolutions, 1.34e6 steps,
  // 34-55 s, energy 6.5e-7, angular momentum 2.2e-7; rtol 1e-11 reached only 173 revolutions in 5e6 steps, 2.0e-7). Quick:
  // 10 revolutions at rtol 1e-8 (25900 steps, 0.7 s, energy 1.9e-6); full: 100 at 1e-10.
  CaseSpec bdf = c;
  bdf.run.solver = "ida-klu";
  bdf.run.t_end_s = (args.quick ? 10 : 100) * rev_s;
  bdf.solver = WithRtol(bdf.solver, args.quick ? 1e-8 : 1e-10);
  bdf.solver.max_steps = 5'000'000;
  t0 = std::chrono::steady_clock::now();
  const Drift b = Run(bdf, c.output.interval_s);
  Print("contrast", bdf, rev_s, b, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  WriteCsv(args.out_dir + "/history_bdf.csv",
           kHistoryColumns,
           b.history);

  report.CheckTrue("run finished", d.summary.Succeeded(), d.summary.message);
  const double bound = d.summary.Succeeded() ? limit : -1;  // drifts of an unfinished run prove nothing
  report.CheckLess("max relative energy drift", d.energy, bound, "");
  // Linear momentum is conserved to round-off (measured ~1e-14): Σ(F_A + F_B) = 0 per element,
  // and the midpoint rule keeps linear invariants exactly.
  report.CheckLess("max linear momentum drift / (m Omega a)", d.linear, bound, "");
  report.CheckLess("max relative angular momentum drift", d.angular, bound, "");
  return report.Finish();
}
