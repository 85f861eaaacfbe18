// Launch parameters (paper section 4) on states with known answers: a straight rod moved
// and turned rigidly (pitch, yaw, their rates, bounce and its velocity), a spinning tilted
// rigid body (the paper's H/I rates against the axis rates), the axis rates of a deforming
// rod against a difference of its fitted line, a bowed rod (bend),
// the rigid shot against its flexible twin (same mass, CG, inertias, so the same launch
// parameters for the same rigid motion), and a fired round's spin against the rifling.

#include "models/output/launch_parameters.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "models/output/recorder.h"
#include "models/shot/diagnostics.h"
#include "solvers/solver_factory.h"
#include "support/case_builders.h"

namespace shotdyn {
namespace {

/// Sets every node of `model` to the rigid motion p = c + R (p0 − c0), v = v_c + ω × (p − c),
/// q = R q0, ω_L = Rᵀ... (ω in G); y must already hold the initial state.
void RigidMotion(const ShotModel& model, std::vector<double>& y, const Vec3<double>& shift, const Vec3<double>& rot,
                 const Vec3<double>& v_c, const Vec3<double>& w_G) {
  Vec3<double> c0 = Vec3<double>::Zero();
  double m = 0;
  for (int g = 0; g < model.NodeCount(); ++g) {
    c0 += model.Node(g).mass_kg * model.Node(g).p0_GN_G;
    m += model.Node(g).mass_kg;
  }
  c0 /= m;
  const Quat<double> q_rot = QuatFromRotationVector(rot);
  const Mat3<double> r = QuatToMatrix<double>(q_rot);
  for (int g = 0; g < model.NodeCount(); ++g) {
    const MeshNode& n = model.Node(g);
    double* yn = y.data() + kNodeStateSize * g;
    const Vec3<double> p = c0 + shift + r * (n.p0_GN_G - c0);
    const Vec3<double> v = v_c + w_G.cross(p - c0 - shift);
    const Quat<double> q = QuatMultiply<double>(q_rot, n.q0_GL);
    const Vec3<double> w_l = QuatToMatrix<double>(q).transpose() * w_G;
    for (int k = 0; k < 3; ++k) {
      yn[node_offset::kPosition + k] = p(k);
      yn[node_offset::kVelocity + k] = v(k);
      yn[node_offset::kAngularVelocity + k] = w_l(k);
    }
    for (int k = 0; k < 4; ++k) yn[node_offset::kOrientation + k] = q(k);
  }
}

LaunchState Evaluate(const CaseSpec& c, const Vec3<double>& shift, const Vec3<double>& rot, const Vec3<double>& v,
                     const Vec3<double>& w) {
  const ShotModel model(c);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  RigidMotion(model, y, shift, rot, v, w);
  return LaunchParameters(model).Compute(0.0, y, {});
}

TEST(LaunchParameters, RigidMotionOfAStraightRod) {
  const CaseSpec c = testing::RodCase(10, 0.8, 0.02);
  // Pitched 2 mrad (about z_G, nose up +y) and yawed 1 mrad (about y_G, nose to −z).
  const LaunchState s = Evaluate(c, Vec3<double>(0.3, 1e-3, -2e-3), Vec3<double>(0, 1e-3, 2e-3),
                                 Vec3<double>(500, 0.2, -0.3), Vec3<double>(0, 4.0, -3.0));
  // The rotation vector's small-angle components are the angles to O(θ²) ≈ 1e-6 relative.
  EXPECT_NEAR(s.pitch_rad, 2e-3, 1e-8);
  EXPECT_NEAR(s.yaw_rad, 1e-3, 1e-8);
  // Without spin (ω · e = 0.011 rad/s here) H_z / I_zz = ω_z up to the products of inertia of
  // the mrad tilt (~1e-6 relative); with spin it is not (SpinningTiltedRigidBody… below).
  EXPECT_NEAR(s.pitch_rate_rad_s, -3.0, 3.0 * 1e-5);
  EXPECT_NEAR(s.yaw_rate_rad_s, 4.0, 4.0 * 1e-5);
  EXPECT_NEAR(s.pitch_axis_rate_rad_s, -3.0, 3.0 * 1e-5);
  EXPECT_NEAR(s.yaw_axis_rate_rad_s, 4.0, 4.0 * 1e-5);
  EXPECT_NEAR(s.bounce_y_m, 1e-3, 1e-12);
  EXPECT_NEAR(s.bounce_z_m, -2e-3, 1e-12);
  EXPECT_NEAR(s.bounce_velocity_y_m_s, 0.2, 1e-12);
  EXPECT_NEAR(s.bounce_velocity_z_m_s, -0.3, 1e-12);
  EXPECT_NEAR(s.axial_velocity_m_s, 500.0, 1e-9);
  EXPECT_NEAR(s.travel_m, 0.3, 1e-12);
  EXPECT_LT(s.bend_m, 1e-12);  // a straight rod turned rigidly stays on its fitted line
}

// A symmetric rigid body with axis e (unit, in G), spin p = ω·e and transverse angular
// velocity ω⊥ = ω − p e = e × ė has, about its CG,
//   H = I_t ω⊥ + I_a p e,   I_zz = I_t + (I_a − I_t) e_z²,   I_yy = I_t + (I_a − I_t) e_y².
// Its axis line has pitch θ = atan(e_y/e_x) and yaw ψ = −atan(e_z/e_x), whose rates are
//   θ̇ = (e × ė)_z / (e_x² + e_y²) = ω⊥_z / (1 − e_z²),   ψ̇ = ω⊥_y / (1 − e_y²).
// So H_z/I_zz = [I_t (1 − e_z²) θ̇ + I_a p e_z] / I_zz, and with e ≈ (1, θ, −ψ) to first order
//   H_z/I_zz = θ̇ − (I_a/I_t) p ψ,   H_y/I_yy = ψ̇ + (I_a/I_t) p θ.
// A stubby rod (0.2 m x 60 mm: I_a/I_t = 0.126) spinning at 2000 rad/s and tilted ~1e-2 rad
// makes the spin term (~2.5 rad/s) as large as the axis rates (3 to 4 rad/s).
TEST(LaunchParameters, SpinningTiltedRigidBodyRatesAgainstTheGyroscopicFormula) {
  const int n_el = 10;
  const double length = 0.2, d = 0.06, rho = 7850;
  CaseSpec flexible = testing::RodCase(n_el, length, d);
  CaseSpec rigid = flexible;
  rigid.run.shot_model = RunSpec::ShotModel::kRigid;
  // By hand: a solid cylinder lumped by the trapezoidal rule (half masses at the ends, the
  // rotary inertia ρ J l/2, ρ I l/2 at each end of every element, so it sums exactly):
  // I_a = m d²/8, I_t = m L²/12 (1 + 2/N²) + m d²/16.
  const double m = rho * std::numbers::pi * d * d / 4 * length;
  const double i_a = m * d * d / 8, i_t = m * length * length / 12 * (1 + 2.0 / (n_el * n_el)) + m * d * d / 16;
  const Vec3<double> rot(0.4, 8e-3, 1.2e-2);  // turned 0.4 rad about x, then tilted ~1.4e-2 rad
  const Vec3<double> e = QuatToMatrix<double>(QuatFromRotationVector(rot)) * Vec3<double>::UnitX();
  const double theta = std::atan(e(1) / e(0)), psi = -std::atan(e(2) / e(0));
  const double spin = 2000.0;
  const Vec3<double> u(0.3, 4.0, -3.0), w_perp = u - u.dot(e) * e, w_G = spin * e + w_perp;
  const double theta_dot = w_perp(2) / (1 - e(2) * e(2)), psi_dot = w_perp(1) / (1 - e(1) * e(1));
  const Vec3<double> h = i_t * w_perp + i_a * spin * e;
  const double i_zz = i_t + (i_a - i_t) * e(2) * e(2), i_yy = i_t + (i_a - i_t) * e(1) * e(1);
  for (const CaseSpec* c : {&flexible, &rigid}) {
    SCOPED_TRACE(c == &rigid ? "rigid shot" : "flexible rod in rigid motion");
    const LaunchState s = Evaluate(*c, Vec3<double>(0.1, 1e-4, -2e-4), rot, Vec3<double>(300, 0.2, 0.1), w_G);
    EXPECT_NEAR(s.pitch_rad, theta, 1e-14);
    EXPECT_NEAR(s.yaw_rad, psi, 1e-14);
    // The exact relations: only rounding separates them (rates of a few rad/s, spin 2000).
    EXPECT_NEAR(s.pitch_axis_rate_rad_s, theta_dot, 1e-11);
    EXPECT_NEAR(s.yaw_axis_rate_rad_s, psi_dot, 1e-11);
    EXPECT_NEAR(s.pitch_rate_rad_s, h(2) / i_zz, 1e-9);
    EXPECT_NEAR(s.yaw_rate_rad_s, h(1) / i_yy, 1e-9);
    EXPECT_NEAR(s.spin_rate_rad_s, h(0) / (i_t + (i_a - i_t) * e(0) * e(0)), 1e-9);
    // The first-order formula drops terms of relative size θ², ψ² (≤ 2e-4 here) in e, I_zz
    // and 1 − e_z²: 1e-3 of the larger side bounds them.
    const double spin_term_pitch = -(i_a / i_t) * spin * psi, spin_term_yaw = (i_a / i_t) * spin * theta;
    EXPECT_NEAR(s.pitch_rate_rad_s, theta_dot + spin_term_pitch,
                1e-3 * (std::abs(theta_dot) + std::abs(spin_term_pitch)));
    EXPECT_NEAR(s.yaw_rate_rad_s, psi_dot + spin_term_yaw, 1e-3 * (std::abs(psi_dot) + std::abs(spin_term_yaw)));
    // The spin terms are 2 to 3 rad/s: H/I differs from the axis rates, and from ω_z, ω_y.
    EXPECT_GT(std::abs(s.pitch_rate_rad_s - s.pitch_axis_rate_rad_s), 1.0);
    EXPECT_GT(std::abs(s.yaw_rate_rad_s - s.yaw_axis_rate_rad_s), 1.0);
    EXPECT_GT(std::abs(s.pitch_rate_rad_s - w_G(2)), 1.0);
  }
}

// The axis rates are the derivative of the fitted line: on a bowed rod whose nodes move
// independently, they match a central difference of the fitted pitch and yaw over p ± h v.
TEST(LaunchParameters, AxisRatesAreTheTimeDerivativeOfTheFittedLine) {
  const ShotModel model(testing::RodCase(12, 0.8, 0.02, 2e-3));
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  for (int g = 0; g < model.NodeCount(); ++g) {
    double* yn = y.data() + kNodeStateSize * g;
    yn[node_offset::kPosition + 1] += 1e-3 * std::sin(0.7 * g);  // an arbitrary deformed shape
    yn[node_offset::kPosition + 2] += 5e-4 * std::cos(1.3 * g);
    yn[node_offset::kVelocity + 0] = 400.0 + 0.5 * g;  // and arbitrary node velocities
    yn[node_offset::kVelocity + 1] = 0.3 * std::cos(0.9 * g) - 0.1;
    yn[node_offset::kVelocity + 2] = 0.2 * std::sin(1.7 * g) + 0.05 * g;
  }
  const LaunchParameters lp(model);
  const LaunchState s = lp.Compute(0.0, y, {});
  const double h = 1e-6;
  auto shifted = [&](double dt) {
    std::vector<double> z = y;
    for (int g = 0; g < model.NodeCount(); ++g)
      for (int k = 0; k < 3; ++k)
        z[kNodeStateSize * g + node_offset::kPosition + k] += dt * y[kNodeStateSize * g + node_offset::kVelocity + k];
    return lp.Compute(0.0, z, {});
  };
  const LaunchState plus = shifted(h), minus = shifted(-h);
  // Central difference: truncation ~h² times the third derivative (positions move < 1 µm,
  // ~1e-12 rad/s) and rounding ~1e-16 θ / h ~ 1e-13 rad/s; the rates are 0.1 to 1 rad/s.
  EXPECT_NEAR(s.pitch_axis_rate_rad_s, (plus.pitch_rad - minus.pitch_rad) / (2 * h), 1e-8);
  EXPECT_NEAR(s.yaw_axis_rate_rad_s, (plus.yaw_rad - minus.yaw_rad) / (2 * h), 1e-8);
  EXPECT_GT(std::abs(s.pitch_axis_rate_rad_s), 1e-2);
  EXPECT_GT(std::abs(s.yaw_axis_rate_rad_s), 1e-2);
}

TEST(LaunchParameters, BendOfABowedRodIsItsDeviationFromTheFittedLine) {
  const double bow = 1e-3;
  const LaunchState s = Evaluate(testing::RodCase(20, 1.0, 0.01, bow), Vec3<double>::Zero(), Vec3<double>::Zero(),
                                 Vec3<double>::Zero(), Vec3<double>::Zero());
  // Least-squares line through a half-sine δ sin(πs) sampled at 21 nodes: a horizontal line
  // at its mean, ≈ 2δ/π (the discrete mean of 21 samples differs by < 0.2 %). The largest
  // deviation is at the ends, the mean itself: δ · mean.
  double mean = 0;
  for (int i = 0; i <= 20; ++i) mean += bow * std::sin(std::numbers::pi * i / 20.0) / 21.0;
  EXPECT_NEAR(s.bend_m, std::max(mean, bow - mean), 1e-12);
  EXPECT_NEAR(s.pitch_rad, 0.0, 1e-15);
}

TEST(LaunchParameters, RigidShotMatchesItsFlexibleTwinInRigidMotion) {
  CaseSpec flexible = testing::RodCase(12, 0.6, 0.03);
  flexible.parts[0].sections = {{0.2, 0.03, 0.0}, {0.4, 0.02, 0.008}};  // stepped, partly hollow
  CaseSpec rigid = flexible;
  rigid.run.shot_model = RunSpec::ShotModel::kRigid;
  const Vec3<double> shift(0.1, 2e-4, 1e-4), rot(0.3, -1e-3, 2e-3), v(800, 0.1, 0.2), w(1000.0, 2.0, -1.5);
  const LaunchState a = Evaluate(flexible, shift, rot, v, w), b = Evaluate(rigid, shift, rot, v, w);
  // Same mass, CG and inertia tensor (parallel-axis sums of the same lumped nodes), so the
  // same momenta; the rigid body's shape points are the flexible nodes' stations. The spin
  // of 1000 rad/s couples into H_y, H_z through products of inertia of the mrad tilt, which
  // both carry alike except the dropped products of the rigid body (~1e-6 relative).
  EXPECT_NEAR(a.pitch_rad, b.pitch_rad, 1e-12);
  EXPECT_NEAR(a.yaw_rad, b.yaw_rad, 1e-12);
  EXPECT_NEAR(a.pitch_rate_rad_s, b.pitch_rate_rad_s, 1e-3);
  EXPECT_NEAR(a.yaw_rate_rad_s, b.yaw_rate_rad_s, 1e-3);
  EXPECT_NEAR(a.spin_rate_rad_s, b.spin_rate_rad_s, 1e-6 * 1000.0);
  EXPECT_NEAR(a.bounce_velocity_y_m_s, b.bounce_velocity_y_m_s, 1e-12);
  EXPECT_NEAR(a.bounce_y_m, b.bounce_y_m, 1e-15);
}

// The rifled 30 mm round (cases/rifled_30mm.toml), fired through the library: an engraved
// band makes the spin follow the rifling, ω_x = 2π v / (twist · calibre) at the muzzle.
TEST(FiredRound, SpinAtExitFollowsTheRifling) {
  // At 24 elements and rtol 1e-6 rather than the shipped converged 96 and 1e-8: the spin of
  // an engraved band is the rigid-body rate, insensitive to the bending mesh.
  const CaseSpec c = ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml", SolverNames(),
                                  {{"part.projectile.elements", "24"}, {"solver.rtol", "1e-6"}});
  const ShotModel model(c);
  RecorderOptions ro;
  Recorder recorder(model, ro);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size()), times;
  model.InitialState(0.0, y, yp);
  for (int i = 1; i <= 1200; ++i) times.push_back(i * 5e-6);
  auto solver = CreateSolver("ida-klu", c.solver);
  const SolverSummary s = solver->Solve(model, 0.0, y, yp, times, [&](double t, std::span<const double> yy, std::span<const double> yyp) {
    recorder.Observe(t, yy, yyp);
    return !recorder.Done();
  });
  ASSERT_TRUE(recorder.Results().shot_exited) << s.message;
  const LaunchState& e = recorder.Results().at_exit;
  const double k_muzzle = 2 * std::numbers::pi / (28.0 * 0.030);
  // The coupling lags the grooves by τ ω̇ (τ = 1 µs, ω̇ ≈ k a + v² dk/dx ≈ 4e6 rad/s²: 4 rad/s
  // of 7250, 0.06 %), and the exit values are interpolated between 5 µs outputs (≤ 0.05 %).
  EXPECT_NEAR(e.spin_rate_rad_s, k_muzzle * e.axial_velocity_m_s, 2e-3 * k_muzzle * e.axial_velocity_m_s);
  EXPECT_NEAR(e.travel_m, 2.2, 0.01);  // the CG travels as the base does, to the interpolation
}

}  // namespace
}  // namespace shotdyn
