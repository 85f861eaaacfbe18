// V4 gyro check. See gyro.toml for what it shows.
//
// The axis direction a = (p_last − p_first)/|…| is projected onto the plane
// perpendicular to the total angular momentum H (ComputeInvariants; constant for a
// free body), its angle in that plane unwrapped over time and fitted by least squares:
// the slope is the coning rate. Writes history.csv (t, a_y, a_z, tip y, z relative to
// the mass centre, unwrapped angle, |H| drift).

#include <cmath>
#include <cstdio>
#include <numbers>

#include "models/shot/diagnostics.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  CaseSpec c = LoadCase(args, "gyro/gyro.toml");
  if (args.quick) c.run.t_end_s = 0.3;
  const int n_el = c.parts[0].elements;
  // Continuous solid cylinder, analytic from geometry, and its lumped mesh's I_t.
  const SolidCylinder rod = SolidCylinderOf(c.parts[0]);
  const double mass = rod.mass_kg, i_xx = rod.axial_kg_m2, i_t = rod.transverse_kg_m2;
  const double spin = c.initial.spin_rate_rad_s;
  const double w_t = std::hypot(c.initial.angular_velocity_y_rad_s, c.initial.angular_velocity_z_rad_s);
  const double rate_ref = i_xx / i_t * spin;
  // Exact torque-free rate |H|/I_t = (I_xx/I_t) Ω √(1 + tan²θ), tanθ = I_t ω_t / (I_xx Ω):
  // the small-angle formula is low by ≈ tan²θ/2.
  const double tan_theta = i_t * w_t / (i_xx * spin);
  const double rate_exact = rate_ref * std::sqrt(1 + tan_theta * tan_theta);
  // The lumped mesh: node masses at spacing h = L/N with half masses at the ends (the
  // trapezoidal rule), Σ m x² = m L²/12 (1 + 2/N²); rotary inertia sums to m D²/16 exactly.
  const double i_t_lumped = rod.transverse_lumped_kg_m2;
  std::printf("m = %.5f kg, I_xx = %.6e, I_t = %.6e kg m^2 (lumped %d el: %.6e, %+.3f %%)\n", mass, i_xx, i_t, n_el,
              i_t_lumped, 100 * (i_t_lumped / i_t - 1));
  std::printf("coning rate: small-angle (I_xx/I_t) Omega = %.5f rad/s; exact |H|/I_t = %.5f rad/s "
              "(+%.4f %%, cone half-angle %.3f deg)\n",
              rate_ref, rate_exact, 100 * (rate_exact / rate_ref - 1), std::atan(tan_theta) * 180 / std::numbers::pi);
  Report report("gyro");

  const ShotModel model(c);
  const int first = model.GlobalNode(0, 0), last = model.GlobalNode(0, n_el);
  std::vector<std::vector<double>> rows;
  Vec3<double> h_hat, e1, e2;
  double h0 = 0, max_h_drift = 0, prev = 0, unwrapped = 0;
  bool have_basis = false;
  const SolverSummary s = Simulate(c, model, c.output.interval_s, [&](double t, std::span<const double> y) {
    const ShotInvariants inv = ComputeInvariants(model, y);
    Vec3<double> a = NodePosition(y, last) - NodePosition(y, first);
    a.normalize();
    if (!have_basis) {
      h0 = inv.angular_momentum_G.norm();
      h_hat = inv.angular_momentum_G / h0;
      e1 = (a - a.dot(h_hat) * h_hat).normalized();
      e2 = h_hat.cross(e1);
      have_basis = true;
    }
    max_h_drift = std::max(max_h_drift, (inv.angular_momentum_G - h0 * h_hat).norm() / h0);
    const double ang = std::atan2(a.dot(e2), a.dot(e1));
    if (!rows.empty()) {
      double step = ang - prev;
      while (step > std::numbers::pi) step -= 2 * std::numbers::pi;
      while (step < -std::numbers::pi) step += 2 * std::numbers::pi;
      unwrapped += step;
    } else {
      unwrapped = ang;
    }
    prev = ang;
    const Vec3<double> tip = NodePosition(y, last) - inv.cg_G;
    rows.push_back({t, a(1), a(2), tip(1), tip(2), unwrapped, inv.angular_momentum_G.norm() / h0 - 1});
  });
  WriteCsv(args.out_dir + "/history.csv", {"t", "axis_y", "axis_z", "tip_y_m", "tip_z_m", "angle_rad", "h_drift_rel"},
           rows);
  std::printf("%ld steps, %.1f s wall, max |H - H0|/|H0| = %.3g\n", s.steps, s.wall_time_s, max_h_drift);
  report.CheckTrue("run finished", s.Succeeded(), s.message);

  // Least-squares line angle = c0 + rate t over the whole run (several coning periods).
  double st = 0, sa = 0, stt = 0, sta = 0;
  for (const auto& r : rows) {
    st += r[0];
    sa += r[5];
    stt += r[0] * r[0];
    sta += r[0] * r[5];
  }
  const double n = static_cast<double>(rows.size());
  const double rate = (n * sta - st * sa) / (n * stt - st * st);
  std::printf("fitted coning rate %.5f rad/s over %.2f s (%.1f periods); vs exact |H|/I_t: %+.4f %%, "
              "vs lumped-model |H|/I_t estimate %+.4f %%\n",
              rate, c.run.t_end_s, c.run.t_end_s * rate / (2 * std::numbers::pi), 100 * (rate / rate_exact - 1),
              100 * (rate / (rate_exact * i_t / i_t_lumped) - 1));
  // 1 %: the brief's limit. Known differences, all far smaller: the small-angle formula
  // (+0.03 % for this 1.3° cone, above), the lumped mesh's transverse inertia (+0.10 % at
  // 40 elements, above), elastic deflection of the E×1000 rod (strains ~1e-10) and the
  // integration error at rtol 1e-8 over a few periods.
  report.Check("coning rate (least-squares slope of the precession angle)", rate, rate_ref, 0.01, "rad/s");
  // A free body's H is conserved exactly by the semi-discrete model (the damping too has
  // zero net moment); what drifts is the integration error. Measured 2.5e-4 over 0.3 s at
  // these tolerances, falling as they tighten (9.6e-4 -> 4.9e-4 -> 4e-5 over 0.02 s for
  // looser/tighter rtol and atol_angular_velocity); tighter settings cost 20x the steps.
  // 1e-3 bounds the measured drift; it moves the coning rate by < 0.1 %.
  report.CheckLess("max relative drift of the angular momentum vector", max_h_drift, 1e-3, "");
  return report.Finish();
}
