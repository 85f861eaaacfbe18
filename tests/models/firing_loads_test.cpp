// Firing loads through the Load interface: band contact (open, closed, interference,
// friction, tilt, muzzle exit), base pressure (follower, against time and travel) and
// the rifling coupling, each against a hand calculation, and each load's exact
// Jacobian against central finite differences at random states.

#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "models/contact/band_contact.h"
#include "models/loads/base_pressure.h"
#include "models/loads/rifling_coupling.h"
#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

std::shared_ptr<const Bore> StraightBore(double radius = 0.06, double muzzle = 5.0) {
  BoreSpec b;
  b.present = true;
  b.radius_m = radius;
  b.origin_x_m = 0.0;
  b.muzzle_x_m = muzzle;
  return std::make_shared<RigidBore>(b);
}

NodeKinematics<double> At(const Vec3<double>& p, const Vec3<double>& v = Vec3<double>::Zero(),
                          const Quat<double>& q = Quat<double>(1, 0, 0, 0), const Vec3<double>& w = Vec3<double>::Zero()) {
  return {p, v, q, w};
}

/// The wrench on a node in state x: every node of the load in that state (a band or the
/// rifling on a rigid lever has its two node slots on the same node), summed.
NodeWrench<double> Eval(const Load& load, const NodeKinematics<double>& x, double t = 0.0) {
  const size_t k = load.Nodes().size();
  std::vector<NodeKinematics<double>> xs(k, x);
  std::vector<NodeWrench<double>> ws(k);
  load.Evaluate(t, xs, ws);
  NodeWrench<double> w;
  for (const auto& wk : ws) {
    w.f_G += wk.f_G;
    w.m_L += wk.m_L;
  }
  return w;
}

/// A tabulated bent bore that also moves (offsets and angles against time): every term of
/// the bore's centreline, slope and rate is non-zero for the Jacobian checks.
BoreSpec BentMovingBore() {
  BoreSpec bent;
  bent.present = true;
  bent.radius_m = 0.06;
  bent.muzzle_x_m = 5.0;
  bent.profile_x_m = {0.0, 2.0, 5.0};
  bent.profile_y_m = {0.0, 1e-4, -5e-5};
  bent.profile_z_m = {0.0, -2e-5, 3e-5};
  bent.motion_t_s = {0.0, 1.0};
  bent.motion_y_m = {0.0, 1e-3};
  bent.motion_z_m = {0.0, -1e-3};
  bent.motion_pitch_rad = {0.0, 1e-4};
  bent.motion_yaw_rad = {0.0, 2e-4};
  return bent;
}

BandContactParams FrontBand() {
  BandContactParams p;
  p.name = "front";
  p.clearance_m = 2e-4;
  p.stiffness = 1e8;
  p.width_m = 0.02;
  p.radius_m = 0.0598;
  p.smoothing_m = 1e-6;
  return p;
}

TEST(BandContact, OpenWithinTheClearance) {
  const BandContact band(FrontBand(), StraightBore());
  // 0.1 mm offset inside a 0.2 mm clearance: 100 ε from contact, force e^{-100} k ε ≈ 0.
  const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, 1e-4, 0)));
  EXPECT_LT(w.f_G.norm(), 1e-12);
}

TEST(BandContact, ClosedFollowsThePowerLaw) {
  for (double n : {1.0, 1.5}) {
    BandContactParams p = FrontBand();
    p.exponent = n;
    p.stiffness = n == 1.0 ? 1e8 : 1e10;
    const BandContact band(p, StraightBore());
    // Offset 0.3 mm along a diagonal: penetration 0.1 mm = 100 ε, so the smoothed ramp
    // equals the penetration to ε e^{-100}; force k δⁿ pointing back to the axis.
    const double e = 3e-4, a = 0.6;
    const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, e * std::cos(a), e * std::sin(a))));
    const double expected = p.stiffness * std::pow(1e-4, n);
    EXPECT_NEAR(w.f_G(1), -expected * std::cos(a), 1e-9 * expected);
    EXPECT_NEAR(w.f_G(2), -expected * std::sin(a), 1e-9 * expected);
    EXPECT_NEAR(w.f_G(0), 0.0, 1e-12);
  }
}

TEST(BandContact, DampingNeverPullsOnTheBore) {
  BandContactParams p = FrontBand();
  p.damping_n_s_m = 1e5;
  const BandContact band(p, StraightBore());
  // 10 µm into contact (k δ = 1000 N) and separating at 1 m/s: the dashpot's −1e5 N would
  // pull; the band instead lets go (force ≥ 0 towards the axis, i.e. f_y ≤ 0 here).
  const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, 2.1e-4, 0), Vec3<double>(0, -1.0, 0)));
  // What is left is the smooth max's tail, k δ · 0.05 e^{-99/0.05}: zero to any precision.
  EXPECT_LT(std::abs(w.f_G(1)), 1e-12);
  // Pressing further in at 1 cm/s the dashpot adds c v = 1000 N to k δ = 1000 N (the
  // smooth max of width 0.05 changes 1 + f_d/f_el = 2 by 0.05 e^{-40}).
  const NodeWrench<double> a = Eval(band, At(Vec3<double>(1.0, 2.1e-4, 0), Vec3<double>(0, 0.01, 0)));
  EXPECT_NEAR(a.f_G(1), -2000.0, 2.0);
}

TEST(BandContact, InterferenceFitCentresTheBand) {
  BandContactParams p = FrontBand();
  p.clearance_m = -1e-4;  // 0.1 mm interference
  const BandContact band(p, StraightBore());
  EXPECT_LT(Eval(band, At(Vec3<double>(1.0, 0, 0))).f_G.norm(), 1e-9);
  // Within the interference both sides push: F = k[(e + i) − (i − e)] = 2 k e (n = 1).
  const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, 0, 2e-5)));
  EXPECT_NEAR(w.f_G(2), -2.0 * p.stiffness * 2e-5, 1e-6 * 2.0 * p.stiffness * 2e-5);
}

TEST(BandContact, CoulombFrictionAxiallyAndInSpin) {
  BandContactParams p = FrontBand();
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.2;
  p.seat_force_n = 1e4;
  p.slip_velocity_m_s = 0.01;
  const BandContact band(p, StraightBore());
  // 100 m/s forward and 100 rad/s spin on one surface (a smooth bore): the ring slips along
  // s = (100, 100 r) with |s| ≫ v_s, so tanh = 1 to e^{-200} and the friction µ N along −ŝ
  // (anisotropic µ per component): F_x = −µ_a N s_a/|s|, T_x = −µ_c N r s_c/|s|.
  const NodeWrench<double> w =
      Eval(band, At(Vec3<double>(1.0, 0, 0), Vec3<double>(100, 0, 0), Quat<double>(1, 0, 0, 0), Vec3<double>(100, 0, 0)));
  const double s_c = 100 * p.radius_m, s = std::hypot(100.0, s_c);
  EXPECT_NEAR(w.f_G(0), -0.1 * 1e4 * 100 / s, 1e-9);
  EXPECT_NEAR(w.m_L(0), -0.2 * 1e4 * p.radius_m * s_c / s, 1e-9);
  // The band is centred (no net push): the uniform ring gives no transverse force.
  EXPECT_LT(w.f_G.tail<2>().norm(), 1e-9);
}

// The band touches the wall on +y: e = 0.25 mm against a 0.2 mm clearance, so the net push
// is N = k (e − c) = 1e8 · 5e-5 = 5000 N and the contact point is on the wall at r ŷ.
constexpr double kTouchingOffset = 2.5e-4, kTouchingPush = 5000.0;

// Channel order of a band (BandContact::ChannelName).
enum BandChannel { kNormal, kPenetration, kTorque, kFrictionForce, kFrictionPower };
std::array<double, 5> BandChannels(const BandContact& band, const NodeKinematics<double>& x) {
  std::array<double, 5> out{};
  const std::array<NodeKinematics<double>, 2> xs{x, x};
  band.Channels(0.0, xs, out);
  return out;
}

// Tolerances of the hand calculations below: the net push is N − δ (δ = 10⁻⁶ k εⁿ = 10⁻⁴ N,
// 2e-8 of N) and tanh(|s|/v_s) = 1 − 2e-87 at |s| = 1 m/s, v_s = 0.01 m/s: 1e-7 relative.
constexpr double kHandRel = 1e-7;

TEST(BandFriction, OpposesTheContactPointsTransverseSlip) {
  BandContactParams p = FrontBand();
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.2;
  p.slip_velocity_m_s = 0.01;
  const BandContact band(p, StraightBore());
  // The band centre slides in z at 1 m/s: at the contact point on +y that is circumferential
  // slip, so the wall pushes back with µ_c N along −z, and its lever r ŷ about the centre
  // gives r ŷ × (−µ_c N ẑ) = −µ_c N r x̂. No axial slip: no axial friction.
  const NodeKinematics<double> x = At(Vec3<double>(1.0, kTouchingOffset, 0), Vec3<double>(0, 0, 1));
  const NodeWrench<double> w = Eval(band, x);
  const double mu_n = 0.2 * kTouchingPush;
  EXPECT_NEAR(w.f_G(1), -kTouchingPush, kHandRel * kTouchingPush);
  EXPECT_NEAR(w.f_G(2), -mu_n, kHandRel * mu_n);
  EXPECT_NEAR(w.f_G(0), 0.0, 1e-12);
  EXPECT_NEAR(w.m_L(0), -mu_n * p.radius_m, kHandRel * mu_n * p.radius_m);
  EXPECT_NEAR(w.m_L.tail<2>().norm(), 0.0, 1e-12);
  const std::array<double, 5> ch = BandChannels(band, x);
  EXPECT_NEAR(ch[kFrictionForce], mu_n, kHandRel * mu_n);
  EXPECT_NEAR(ch[kFrictionPower], -mu_n * 1.0, kHandRel * mu_n);  // f·s = −µ_c N · 1 m/s
  EXPECT_NEAR(ch[kTorque], -mu_n * p.radius_m, kHandRel * mu_n * p.radius_m);
}

TEST(BandFriction, SpinningBandInContactIsBrakedAndPushedSideways) {
  BandContactParams p = FrontBand();
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.2;
  p.seat_force_n = 1e3;
  p.slip_velocity_m_s = 0.01;
  const BandContact band(p, StraightBore());
  // Spin 100 rad/s: the contact point r ŷ moves at ω x̂ × r ŷ = ω r ẑ, so the wall's friction
  // is µ_c N along −z (a net transverse force, tangential) and its torque is −µ_c N r about x.
  // The seat force is a uniform ring: torque −µ_c N_seat r, no transverse force.
  const NodeKinematics<double> x =
      At(Vec3<double>(1.0, kTouchingOffset, 0), Vec3<double>::Zero(), Quat<double>(1, 0, 0, 0), Vec3<double>(100, 0, 0));
  const NodeWrench<double> w = Eval(band, x);
  const double mu = 0.2, r = p.radius_m;
  EXPECT_NEAR(w.f_G(2), -mu * kTouchingPush, kHandRel * mu * kTouchingPush);
  EXPECT_NEAR(w.f_G(0), 0.0, 1e-12);
  const double torque = -mu * (kTouchingPush + 1e3) * r;
  EXPECT_NEAR(w.m_L(0), torque, kHandRel * std::abs(torque));
  EXPECT_NEAR(BandChannels(band, x)[kTorque], torque, kHandRel * std::abs(torque));
  // Spinning the other way reverses both.
  const NodeWrench<double> back =
      Eval(band, At(Vec3<double>(1.0, kTouchingOffset, 0), Vec3<double>::Zero(), Quat<double>(1, 0, 0, 0),
                    Vec3<double>(-100, 0, 0)));
  EXPECT_NEAR(back.f_G(2), mu * kTouchingPush, kHandRel * mu * kTouchingPush);
  EXPECT_NEAR(back.m_L(0), -torque, kHandRel * std::abs(torque));
}

TEST(BandFriction, AxialFrictionActsAtTheWallWithItsMomentAboutTheNode) {
  BandContactParams p = FrontBand();
  p.friction_axial = 0.1;
  p.slip_velocity_m_s = 0.01;
  // The band centre a = (0.05, 0.25 mm, 0) from the node (a rigid lever), touching on +y.
  p.point.offset_L = Vec3<double>(0.05, kTouchingOffset, 0);
  const BandContact band(p, StraightBore());
  const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, 0, 0), Vec3<double>(100, 0, 0)));
  // Axial friction −µ_a N x̂ at the wall point a + r ŷ, normal −N ŷ through the band centre:
  // m_z = (a × (−N ŷ))_z + ((a + r ŷ) × (−µ_a N x̂))_z = −a_x N + (a_y + r) µ_a N.
  const double n = kTouchingPush, mu_n = 0.1 * n;
  EXPECT_NEAR(w.f_G(0), -mu_n, kHandRel * mu_n);
  const double m_z = -0.05 * n + (kTouchingOffset + p.radius_m) * mu_n;
  EXPECT_NEAR(w.m_L(2), m_z, kHandRel * n * 0.05);
  EXPECT_NEAR(w.m_L(0), 0.0, 1e-12);
  EXPECT_NEAR(w.m_L(1), 0.0, 1e-12);
}

TEST(BandFriction, TwoSurfacesOfASlippingBandEachSaturate) {
  // A slipping band in a rifled bore: the band slides axially on the bore while the shot
  // turns inside it, so each slip has its own law: −µ_a N and −µ_c N r, not split by ŝ.
  BandContactParams p = FrontBand();
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.2;
  p.seat_force_n = 1e4;
  p.slip_velocity_m_s = 0.01;
  p.grooves_turn = true;
  p.twist.k_origin_rad_m = p.twist.k_muzzle_rad_m = 0.5;  // grooves at 0.5 · 100 = 50 rad/s
  p.twist.muzzle_x_m = 5.0;
  const BandContact band(p, StraightBore());
  const NodeWrench<double> w =
      Eval(band, At(Vec3<double>(1.0, 0, 0), Vec3<double>(100, 0, 0), Quat<double>(1, 0, 0, 0), Vec3<double>(100, 0, 0)));
  EXPECT_NEAR(w.f_G(0), -0.1 * 1e4, 1e-9);
  EXPECT_NEAR(w.m_L(0), -0.2 * 1e4 * p.radius_m, 1e-9);
}

TEST(BandContact, TiltMomentRestoresTheAxis) {
  BandContactParams p = FrontBand();
  p.clearance_m = -1e-4;  // in contact all round
  p.tilt_stiffness_n_m_rad = 1e5;
  const BandContact band(p, StraightBore());
  // Node pitched by 1 mrad about z: restoring moment −k_θ sin θ about z.
  const Quat<double> q = QuatFromRotationVector(Vec3<double>(0, 0, 1e-3));
  const NodeWrench<double> w = Eval(band, At(Vec3<double>(1.0, 0, 0), Vec3<double>::Zero(), q));
  EXPECT_NEAR(w.m_L(2), -1e5 * std::sin(1e-3), 1e-6);
}

TEST(BandContact, StopsTouchingPastTheMuzzle) {
  BandContactParams p = FrontBand();
  const BandContact band(p, StraightBore(0.06, 5.0));
  const Vec3<double> off(0, 3e-4, 0);
  EXPECT_GT(Eval(band, At(Vec3<double>(4.9, 0, 0) + off)).f_G.norm(), 1e3);
  // One width past the muzzle the fade factor is 1/(1 + e^{8}) ≈ 3e-4: the band is out.
  EXPECT_LT(Eval(band, At(Vec3<double>(5.02, 0, 0) + off)).f_G.norm(), 4e-4 * 1e4);
}

TEST(BasePressure, FollowerForceAlongTheBaseAxis) {
  PressureSpec s;
  s.curve = PressureSpec::Curve::kBuiltIn;
  s.part = "shot";
  s.area_m2 = 0.01;
  s.peak_pa = 500e6;
  s.time_to_peak_s = 2e-3;
  s.shot_start_pa = 50e6;
  const BasePressure load(s, 0, Vec3<double>::Zero(), 0.0, 5.0);
  const Quat<double> q = QuatFromRotationVector(Vec3<double>(0, 0, 0.01));
  const NodeWrench<double> at_peak = Eval(load, At(Vec3<double>(1.0, 0, 0), Vec3<double>::Zero(), q), 2e-3);
  EXPECT_NEAR(at_peak.f_G.norm(), 500e6 * 0.01, 1.0);
  EXPECT_NEAR(at_peak.f_G(1) / at_peak.f_G(0), std::tan(0.01), 1e-12);
  EXPECT_NEAR(Eval(load, At(Vec3<double>(1.0, 0, 0)), 0.0).f_G(0), 50e6 * 0.01, 1e-6);
  // τ = 2: g = 4 e^{-2}.
  EXPECT_NEAR(Eval(load, At(Vec3<double>(1.0, 0, 0)), 4e-3).f_G(0), 500e6 * 4 * std::exp(-2.0) * 0.01, 1e-3);
  // Past the muzzle the push fades as 1/(1 + e^{d/1 mm}): 10 mm out it is e^{-10} of p A,
  // 30 mm out nothing is left (e^{-30} p A ≈ 5e-7 N).
  EXPECT_NEAR(Eval(load, At(Vec3<double>(5.01, 0, 0)), 2e-3).f_G.norm(), 5e6 / (1 + std::exp(10.0)), 1e-6);
  EXPECT_LT(Eval(load, At(Vec3<double>(5.03, 0, 0)), 2e-3).f_G.norm(), 1e-6);
}

TEST(BasePressure, TableAgainstTravel) {
  PressureSpec s;
  s.curve = PressureSpec::Curve::kTable;
  s.against = PressureSpec::Against::kTravel;
  s.area_m2 = 0.01;
  s.table_x = {0.0, 1.0, 2.0};
  s.table_p_pa = {100e6, 300e6, 100e6};
  const BasePressure load(s, 0, Vec3<double>::Zero(), 0.5, 10.0);
  EXPECT_NEAR(Eval(load, At(Vec3<double>(1.0, 0, 0))).f_G(0), 200e6 * 0.01, 1e-3);  // travel 0.5
}

TEST(RiflingCoupling, TorqueOnlyWhileSlippingAndNeverProducesPower) {
  TwistLaw twist;
  twist.k_origin_rad_m = twist.k_muzzle_rad_m = 2 * std::numbers::pi / 3.6;  // 30 calibres per turn of 120 mm
  twist.muzzle_x_m = 5.0;
  const RiflingCoupling load("driving", MaterialPoint{}, twist, 1e3, 5.0, 0.02);
  const double v = 500.0, k = twist.k_muzzle_rad_m;
  const NodeWrench<double> locked =
      Eval(load, At(Vec3<double>(1, 0, 0), Vec3<double>(v, 0, 0), Quat<double>(1, 0, 0, 0), Vec3<double>(k * v, 0, 0)));
  EXPECT_NEAR(locked.m_L.norm() + locked.f_G.norm(), 0.0, 1e-9);
  for (double slip : {-5.0, 3.0}) {
    const Vec3<double> w(k * v + slip, 0, 0), vel(v, 0, 0);
    const NodeWrench<double> f = Eval(load, At(Vec3<double>(1, 0, 0), vel, Quat<double>(1, 0, 0, 0), w));
    EXPECT_NEAR(f.m_L(0), -1e3 * slip, 1e-9);
    const double power = f.f_G.dot(vel) + f.m_L.dot(w);
    EXPECT_NEAR(power, -1e3 * slip * slip, 1e-6 * 1e3 * slip * slip);
  }
}

/// Packs / unpacks one node state as 13 numbers, for the finite-difference check.
Eigen::VectorXd Pack(const NodeKinematics<double>& x) {
  Eigen::VectorXd v(13);
  v << x.p_GN_G, x.v_GN_G, x.q_GL, x.w_GN_L;
  return v;
}
NodeKinematics<double> Unpack(const Eigen::VectorXd& v) {
  return {v.segment<3>(0), v.segment<3>(3), v.segment<4>(6), v.segment<3>(10)};
}

/// The load's exact Jacobian against central differences, all its nodes in state x_k.
void ExpectExactJacobian(const Load& load, std::span<const NodeKinematics<double>> x, double t) {
  const auto k = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6 * k, 13 * k);
  load.Jacobian(t, x, jac);
  Eigen::VectorXd packed(13 * k);
  for (Eigen::Index n = 0; n < k; ++n) packed.segment(13 * n, 13) = Pack(x[static_cast<size_t>(n)]);
  auto f = [&](const Eigen::VectorXd& s, Eigen::VectorXd& out) {
    std::vector<NodeKinematics<double>> xs;
    for (Eigen::Index n = 0; n < k; ++n) xs.push_back(Unpack(s.segment(13 * n, 13)));
    std::vector<NodeWrench<double>> ws(static_cast<size_t>(k));
    load.Evaluate(t, xs, ws);
    out.resize(6 * k);
    for (Eigen::Index n = 0; n < k; ++n) out.segment(6 * n, 6) << ws[static_cast<size_t>(n)].f_G, ws[static_cast<size_t>(n)].m_L;
  };
  // Relative step 1e-7 of max(|x|, 1) is ≤ 1e-7 m, well inside the 1 µm smoothing and the
  // 0.01 m/s friction regularisation; central differences are then good to ~1e-6 relative.
  EXPECT_TRUE(testing::CheckJacobian(f, packed, jac, 1e-5, 1e-7)) << load.Name();
}
void ExpectExactJacobian(const Load& load, const NodeKinematics<double>& x, double t) {
  const std::vector<NodeKinematics<double>> xs(load.Nodes().size(), x);
  ExpectExactJacobian(load, xs, t);
}

TEST(FiringLoads, ExactJacobiansAtRandomStates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BandContactParams p = FrontBand();
  p.damping_n_s_m = 1e3;
  p.tilt_stiffness_n_m_rad = 1e5;
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.15;
  p.seat_force_n = 2e3;
  p.point.offset_L = Vec3<double>(0.01, 2e-5, -1e-5);
  p.axis_L = Vec3<double>(1, 1e-3, 0).normalized();
  p.slip_velocity_m_s = 1.0;
  p.smoothing_m = 2e-5;
  p.grooves_turn = true;
  p.twist.k_origin_rad_m = 1.0;
  p.twist.k_muzzle_rad_m = 2.0;
  p.twist.muzzle_x_m = 5.0;
  const BoreSpec bent = BentMovingBore();
  const BandContact band(p, std::make_shared<RigidBore>(bent));
  PressureSpec ps;
  ps.curve = PressureSpec::Curve::kTable;
  ps.against = PressureSpec::Against::kTravel;
  ps.area_m2 = 0.01;
  ps.table_x = {0.0, 3.0};
  ps.table_p_pa = {1e8, 3e8};
  const BasePressure pressure(ps, 0, Vec3<double>(-0.1, 0, 0), 0.0, 5.0);
  TwistLaw twist = p.twist;
  MaterialPoint lever;
  lever.offset_L = Vec3<double>(0.02, 0, 0);
  const RiflingCoupling rifling("driving", lever, twist, 1e2, 5.0, 0.02);
  for (int trial = 0; trial < 20; ++trial) {
    // Offsets straddling contact (clearance 0.2 mm ± 60 µm), travel in the bore, spinning.
    const double r = 2e-4 + 6e-5 * u(rng), a = 3.0 * u(rng);
    const NodeKinematics<double> x = At(Vec3<double>(2.5 + u(rng), r * std::cos(a), r * std::sin(a)),
                                        Vec3<double>(300 + 100 * u(rng), 0.5 * u(rng), 0.5 * u(rng)),
                                        QuatFromRotationVector(Vec3<double>(3 * u(rng), 2e-3 * u(rng), 2e-3 * u(rng))) * (1 + 1e-3 * u(rng)),
                                        Vec3<double>(500 * u(rng), 2 * u(rng), 2 * u(rng)));
    ExpectExactJacobian(band, x, 0.3 + 0.2 * u(rng));
    ExpectExactJacobian(pressure, x, 0.0);
    ExpectExactJacobian(rifling, x, 0.0);
  }
}

}  // namespace
}  // namespace shotdyn

namespace shotdyn {
namespace {

TEST(BandContact, SlippingBandTorqueActsAgainstTheGrooveRate) {
  BandContactParams p = FrontBand();
  p.clearance_m = -1e-4;  // seated: N = 2 k |c| = 2e4 N
  p.friction_circumferential = 0.1;
  p.slip_velocity_m_s = 1e-3;
  p.grooves_turn = true;
  p.twist.k_origin_rad_m = p.twist.k_muzzle_rad_m = 2.0;
  p.twist.muzzle_x_m = 5.0;
  const BandContact band(p, StraightBore());
  // Grooves at k v = 2 · 300 = 600 rad/s; the shot spinning at 500 lags, so the band drives
  // it forward with µ N r; spinning at 700 it is braked by the same torque.
  for (double w : {500.0, 700.0}) {
    const NodeWrench<double> f =
        Eval(band, At(Vec3<double>(1, 0, 0), Vec3<double>(300, 0, 0), Quat<double>(1, 0, 0, 0), Vec3<double>(w, 0, 0)));
    const double expected = 0.1 * 2.0 * p.stiffness * 1e-4 * p.radius_m * (w < 600 ? 1.0 : -1.0);
    EXPECT_NEAR(f.m_L(0), expected, 1e-9 * std::abs(expected)) << w;
  }
}

}  // namespace
}  // namespace shotdyn

namespace shotdyn {
namespace {

/// A band on an element (nodes 0, 1 at 0.1 m apart, ξ = 0.37), every friction term active.
BandContactParams FrictionBandOnAnElement(double clearance_m) {
  BandContactParams p = FrontBand();
  p.clearance_m = clearance_m;
  p.damping_n_s_m = 1e3;
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.15;
  p.seat_force_n = 2e3;
  p.slip_velocity_m_s = 1.0;
  p.smoothing_m = 2e-5;
  p.point = {{0, 1}, 0.37, true, Vec3<double>(0, 2e-5, -1e-5)};
  return p;
}

/// Two nodes of an element near x0, off the axis by ~offset_m, moving at ~speed_m_s with
/// spin ~spin_rad_s: offsets straddle contact, speeds reach into the friction's regularised
/// range when small.
std::vector<NodeKinematics<double>> RandomElement(std::mt19937& rng, double offset_m, double speed_m_s,
                                                  double spin_rad_s) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<NodeKinematics<double>> x;
  const double a = 3.0 * u(rng);
  for (int k = 0; k < 2; ++k) {
    const double r = offset_m * (1.0 + 0.3 * u(rng));
    x.push_back(At(Vec3<double>(2.5 + 0.1 * k, r * std::cos(a) + 1e-5 * u(rng), r * std::sin(a) + 1e-5 * u(rng)),
                   Vec3<double>(speed_m_s * (1 + 0.5 * u(rng)), speed_m_s * 0.01 * u(rng) + u(rng), u(rng)),
                   QuatFromRotationVector(Vec3<double>(3 * u(rng), 2e-3 * u(rng), 2e-3 * u(rng))),
                   Vec3<double>(spin_rad_s * u(rng), 2 * u(rng), 2 * u(rng))));
  }
  return x;
}

double Power(std::span<const NodeKinematics<double>> x, std::span<const NodeWrench<double>> w) {
  double p = 0.0;
  for (size_t k = 0; k < x.size(); ++k) p += w[k].f_G.dot(x[k].v_GN_G) + w[k].m_L.dot(x[k].w_GN_L);
  return p;
}

TEST(BandFriction, OnlyDissipatesAndItsPowerIsTheChannels) {
  // Against a bore at rest, friction's power over the nodes, Σ f·v + m·ω of the band's
  // wrench minus the same band's without friction, is f·s ≤ 0. Clearance and interference
  // bands, fast and slow slip, spinning and not.
  std::mt19937 rng(13);
  const auto bore = StraightBore();
  int touching = 0;
  for (double clearance : {1e-4, -1e-4})
    for (auto [speed, spin] : {std::pair{300.0, 500.0}, std::pair{0.5, 20.0}, std::pair{0.0, 0.0}})
      for (int trial = 0; trial < 20; ++trial) {
        const BandContactParams p = FrictionBandOnAnElement(clearance);
        BandContactParams frictionless = p;
        frictionless.friction_axial = frictionless.friction_circumferential = 0.0;
        const BandContact band(p, bore), bare(frictionless, bore);
        const auto x = RandomElement(rng, 1e-4, speed, spin);
        std::vector<NodeWrench<double>> w(2), w0(2);
        static_cast<const Load&>(band).Evaluate(0.0, x, w);
        static_cast<const Load&>(bare).Evaluate(0.0, x, w0);
        for (size_t k = 0; k < 2; ++k) {
          w[k].f_G -= w0[k].f_G;
          w[k].m_L -= w0[k].m_L;
        }
        const double power = Power(x, w);
        std::array<double, 5> ch{};
        band.Channels(0.0, x, ch);
        // Round-off: the friction force (≤ µ N ~ 1e3 N) times node speeds (≤ 500 m/s, and
        // ω r ≈ 30 m/s) is ~1e6 W; 1e-9 of that is far below any real power.
        const double scale = 1e-9 * (ch[kFrictionForce] + 1.0) * (speed + spin * p.radius_m + 1.0);
        EXPECT_LE(power, scale) << clearance << " " << speed << " " << trial;
        EXPECT_NEAR(power, ch[kFrictionPower], scale) << clearance << " " << speed << " " << trial;
        if (ch[kNormal] > 100.0 && speed > 0) {
          ++touching;
          EXPECT_LT(power, 0.0);
        }
      }
  EXPECT_GT(touching, 20);  // the random offsets do reach contact
}

TEST(BandFriction, ExactJacobianOnAnElementAtRandomStates) {
  // One surface (smooth bore) and two (slipping band), clearance and interference, on a bent
  // bore that moves, at fast and slow slip: the point term's lever, slip and split N_p / N_r.
  std::mt19937 rng(17);
  const BoreSpec bent = BentMovingBore();
  const auto bore = std::make_shared<RigidBore>(bent);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (bool slipping : {false, true})
    for (double clearance : {1e-4, -1e-4})
      for (auto [speed, spin] : {std::pair{300.0, 500.0}, std::pair{0.5, 5.0}})
        for (int trial = 0; trial < 5; ++trial) {
          BandContactParams p = FrictionBandOnAnElement(clearance);
          p.grooves_turn = slipping;
          p.twist.k_origin_rad_m = p.twist.k_muzzle_rad_m = 1.5;
          p.twist.muzzle_x_m = 5.0;
          const BandContact band(p, bore);
          ExpectExactJacobian(band, RandomElement(rng, 1e-4, speed, spin), 0.3 + 0.2 * u(rng));
        }
}

}  // namespace
}  // namespace shotdyn
