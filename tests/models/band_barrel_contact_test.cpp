// BandBarrelContact (models/coupling/band_barrel_contact.h): a band against a flexible,
// recoiling barrel. Its Jacobian over the 52 states of shot a, shot b, barrel a, barrel b
// matches finite differences; action = reaction (zero net force and moment on shot + barrel);
// its segment follows the band along the barrel; and on a straight barrel the power of all its
// wrenches is the friction power (≤ 0) plus the normal force's −N ė, with ė by finite
// differences in time (an independent account of the law's slip and wall velocities).

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "models/coupling/band_barrel_contact.h"
#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

using Kin = NodeKinematics<double>;
constexpr int kShotA = 0, kShotB = 1, kBarrel0 = 2;  // barrel nodes 2, 3, 4: two 0.5 m elements

BeamPath Barrel() { return BeamPath({{2, 3}, {3, 4}}, {{0.0, 0.5}, {0.5, 1.0}}); }

BandContactParams Band(bool grooves, bool tilt_and_damping) {
  BandContactParams p;
  p.name = "front";
  p.point = {{kShotA, kShotB}, 0.37, true, Vec3<double>(0, 2e-5, -1e-5)};
  p.clearance_m = 1e-4;
  p.stiffness = 1e9;
  p.width_m = 0.02;
  p.radius_m = 0.06;
  p.smoothing_m = 2e-5;
  p.damping_n_s_m = tilt_and_damping ? 1e3 : 0.0;
  p.tilt_stiffness_n_m_rad = tilt_and_damping ? 1e5 : 0.0;
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.15;
  p.seat_force_n = 2e3;
  p.slip_velocity_m_s = 1.0;
  p.grooves_turn = grooves;
  return p;
}

TwistLaw Twist() {
  TwistLaw t;
  t.k_origin_rad_m = 10.0;
  t.k_muzzle_rad_m = 20.0;
  t.origin_x_m = 0.0;
  t.muzzle_x_m = 1.0;
  return t;
}

void Put(std::vector<double>& y, int node, const Kin& k) {
  double* p = y.data() + kNodeStateSize * node;
  for (int c = 0; c < 3; ++c) {
    p[node_offset::kPosition + c] = k.p_GN_G(c);
    p[node_offset::kVelocity + c] = k.v_GN_G(c);
    p[node_offset::kAngularVelocity + c] = k.w_GN_L(c);
  }
  for (int c = 0; c < 4; ++c) p[node_offset::kOrientation + c] = k.q_GL(c);
}

/// A shot element (0.05 m) with its band near station `x_band`, ~0.1 mm off the axis (in and
/// out of the 0.1 mm clearance), fast and spinning, in a barrel bent by ~10 µm, recoiling at
/// −5 m/s, whipping at ~0.1 m/s and twisting. straight: the barrel's nodes on one line along x
/// and turned about x only (its centreline then has zero slope).
std::vector<double> State(std::mt19937& rng, double x_band, bool straight) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> y(static_cast<size_t>(kNodeStateSize * 5), 0.0);
  for (int k = 0; k < 2; ++k)
    Put(y, k, {Vec3<double>(x_band - 0.0185 + 0.05 * k, 1e-4 * (1.0 + 0.6 * u(rng)), 3e-5 * u(rng)),
               Vec3<double>(300 + u(rng), u(rng), u(rng)),
               QuatFromRotationVector(Vec3<double>(2 * u(rng), 0.002 * u(rng), 0.002 * u(rng))),
               Vec3<double>(500 * u(rng), 5 * u(rng), 5 * u(rng))});
  if (straight) {
    // One angular velocity for the shot's two nodes (a rigidly spinning, whirling shot): the
    // band point's velocity v + ω × arm is then exactly the rate of its position (with two
    // different ω the interpolated one is the virtual-work velocity, not the nlerp frame's).
    Kin a = GatherNode(y, 0), b = GatherNode(y, 1);
    b.w_GN_L = QuatToMatrix<double>(b.q_GL).transpose() * (QuatToMatrix<double>(a.q_GL) * a.w_GN_L);
    Put(y, 1, b);
  }
  const Vec3<double> whip(-5.0, 0.1 * u(rng), 0.1 * u(rng));
  for (int k = 0; k < 3; ++k) {
    const double bend = straight ? 0.0 : 1e-5;
    Put(y, kBarrel0 + k,
        {Vec3<double>(0.5 * k - 0.01 + bend * 1e-2 * u(rng), bend * u(rng), bend * u(rng)),
         straight ? whip : Vec3<double>(-5.0 + 0.01 * u(rng), 0.1 * u(rng), 0.1 * u(rng)),
         QuatFromRotationVector(Vec3<double>(0.1 * u(rng), straight ? 0.0 : 2e-5 * u(rng), straight ? 0.0 : 2e-5 * u(rng))),
         Vec3<double>(2 * u(rng), straight ? 0.0 : 0.1 * u(rng), straight ? 0.0 : 0.1 * u(rng))});
  }
  return y;
}

/// The states of `nodes` (in order) packed into one vector, as the local Jacobian's columns.
template <size_t N>
Eigen::VectorXd Pack(const std::vector<double>& y, const std::array<int, N>& nodes) {
  Eigen::VectorXd packed(static_cast<Eigen::Index>(kNodeStateSize * N));
  for (size_t n = 0; n < N; ++n)
    for (int k = 0; k < kNodeStateSize; ++k)
      packed(static_cast<Eigen::Index>(kNodeStateSize * n) + k) = y[static_cast<size_t>(kNodeStateSize * nodes[n] + k)];
  return packed;
}

/// `y` with the states of `nodes` replaced by the packed vector `v` (Pack's inverse).
template <size_t N>
std::vector<double> Unpack(std::vector<double> y, const std::array<int, N>& nodes, const Eigen::VectorXd& v) {
  for (size_t n = 0; n < N; ++n)
    for (int k = 0; k < kNodeStateSize; ++k)
      y[static_cast<size_t>(kNodeStateSize * nodes[n] + k)] = v(static_cast<Eigen::Index>(kNodeStateSize * n) + k);
  return y;
}

std::vector<double> Advance(const std::vector<double>& y, double dt) {
  std::vector<double> z = y;
  for (int n = 0; n < 5; ++n) {
    Kin k = GatherNode(y, n);
    k.p_GN_G += dt * k.v_GN_G;
    k.q_GL = QuatMultiply<double>(k.q_GL, QuatFromRotationVector(dt * k.w_GN_L));
    Put(z, n, k);
  }
  return z;
}

TEST(BandBarrelContact, HasAnExactJacobianOverShotAndBarrelStates) {
  std::mt19937 rng(7);
  for (bool grooves : {false, true}) {
    const BandBarrelContact band(Band(grooves, true), Barrel(), 0.06, Twist());
    for (int trial = 0; trial < 6; ++trial) {
      const std::vector<double> y0 = State(rng, 0.2 + 0.12 * trial, false);
      const std::vector<double> yp(y0.size(), 0.0);
      const int s = band.ActiveSegment({0.0, y0, yp});
      ASSERT_GE(s, 0);
      const auto nodes = band.SegmentNodes(s);
      const Eigen::VectorXd packed = Pack(y0, nodes);
      auto f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
        const std::vector<double> y = Unpack(y0, nodes, v);
        std::array<double, 24> r;
        band.SegmentResidual(s, {0.0, y, yp}, r);
        out = Eigen::Map<Eigen::VectorXd>(r.data(), 24);
      };
      std::vector<double> jac(24 * 52);
      band.SegmentJacobian(s, {0.0, y0, yp}, 1.0, jac);
      const Eigen::MatrixXd analytic = Eigen::Map<Eigen::Matrix<double, 24, 52, Eigen::RowMajor>>(jac.data());
      // Step 1e-7 of max(|x|, 1) ≤ 1e-7 m, inside the 20 µm smoothing: central differences
      // are good to ~1e-6 of the Jacobian's scale (as the rigid-bore band's check).
      EXPECT_TRUE(testing::CheckJacobian(f, packed, analytic, 1e-5, 1e-7)) << "grooves " << grooves << " trial " << trial;
    }
  }
}

TEST(BandBarrelContact, OnARigidPartHasAnExactJacobianToo) {
  // A rigid part's band is a lever from its one node (nodes a == b): the segment's footprint
  // names node a twice, and the two copies' rows and columns add in the assembler.
  std::mt19937 rng(13);
  BandContactParams p = Band(false, true);
  p.point = {{kShotA, kShotA}, 0.0, false, Vec3<double>(0.0185, 2e-5, -1e-5)};
  const BandBarrelContact band(p, Barrel(), 0.06, Twist());
  for (int trial = 0; trial < 3; ++trial) {
    const std::vector<double> y0 = State(rng, 0.3 + 0.2 * trial, false);
    const int s = band.ActiveSegment({0.0, y0, {}});
    ASSERT_GE(s, 0);
    const auto nodes = band.SegmentNodes(s);
    ASSERT_EQ(nodes[0], nodes[1]);
    // Node a's 13 states once, then barrel a and b: the local Jacobian's two copies of node a
    // summed, as the assembler's scatter does.
    const std::array<int, 3> distinct{nodes[0], nodes[2], nodes[3]};
    const Eigen::VectorXd packed = Pack(y0, distinct);
    auto f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      const std::vector<double> y = Unpack(y0, distinct, v);
      std::array<double, 24> r;
      band.SegmentResidual(s, {0.0, y, {}}, r);
      out.resize(18);
      for (int k = 0; k < 6; ++k) out(k) = r[static_cast<size_t>(k)] + r[static_cast<size_t>(6 + k)];
      for (int k = 0; k < 12; ++k) out(6 + k) = r[static_cast<size_t>(12 + k)];
    };
    std::vector<double> jac(24 * 52);
    band.SegmentJacobian(s, {0.0, y0, {}}, 1.0, jac);
    const Eigen::Matrix<double, 24, 52, Eigen::RowMajor> local = Eigen::Map<Eigen::Matrix<double, 24, 52, Eigen::RowMajor>>(jac.data());
    Eigen::MatrixXd summed = Eigen::MatrixXd::Zero(18, 39);
    auto col = [](int c) { return c < 26 ? c % 13 : c - 13; };  // node copies 0, 1 → 0; barrel → 13..38
    auto row = [](int r) { return r < 12 ? r % 6 : r - 6; };
    for (int r = 0; r < 24; ++r)
      for (int c = 0; c < 52; ++c) summed(row(r), col(c)) += local(r, c);
    // As the flexible-part check: step 1e-7 inside the smoothing, 1e-5 of the scale.
    EXPECT_TRUE(testing::CheckJacobian(f, packed, summed, 1e-5, 1e-7)) << trial;
  }
}

TEST(BandBarrelContact, PowerHasAnExactGradient) {
  std::mt19937 rng(12);
  const BandBarrelContact band(Band(true, true), Barrel(), 0.06, Twist());
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<double> y0 = State(rng, 0.25 + 0.15 * trial, false);
    const int s = band.ActiveSegment({0.0, y0, {}});
    ASSERT_GE(s, 0);
    const auto nodes = band.SegmentNodes(s);
    const Eigen::VectorXd packed = Pack(y0, nodes);
    auto f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      const std::vector<double> y = Unpack(y0, nodes, v);
      out.resize(1);
      out(0) = band.Power(s, 0.0, y);
    };
    std::vector<double> grad(52);
    const double p = band.Power(s, 0.0, y0, grad);
    EXPECT_NEAR(p, band.Power(s, 0.0, y0), 1e-12 * std::abs(p));
    const Eigen::MatrixXd analytic = Eigen::Map<Eigen::Matrix<double, 1, 52>>(grad.data());
    // As the wrench Jacobian's check: step 1e-7, inside the smoothing; 1e-5 of the scale.
    EXPECT_TRUE(testing::CheckJacobian(f, packed, analytic, 1e-5, 1e-7)) << trial;
  }
}

TEST(BandBarrelContact, ActionEqualsReaction) {
  std::mt19937 rng(8);
  const BandBarrelContact band(Band(true, true), Barrel(), 0.06, Twist());
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> y = State(rng, 0.1 + 0.04 * trial, false);
    const int s = band.ActiveSegment({0.0, y, {}});
    ASSERT_GE(s, 0);
    std::array<NodeWrench<double>, 4> w;
    band.Wrenches(s, 0.0, y, w);
    const auto nodes = band.SegmentNodes(s);
    Vec3<double> force = Vec3<double>::Zero(), moment = Vec3<double>::Zero();
    double scale = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      const Kin n = GatherNode(y, nodes[k]);
      force += w[k].f_G;
      moment += n.p_GN_G.cross(w[k].f_G) + QuatToMatrix<double>(n.q_GL) * w[k].m_L;
      scale = std::max(scale, w[k].f_G.norm());
    }
    ASSERT_GT(scale, 1e3);  // the band is pressed against the wall (~1e4 N), not idle
    // Zero to round-off: sums of ~1e4 N terms (1e-16 relative, a few hundred operations);
    // moments about the origin have lever ≤ 1 m.
    EXPECT_LT(force.norm(), 1e-9 * scale) << trial;
    EXPECT_LT(moment.norm(), 1e-9 * scale) << trial;
  }
}

TEST(BandBarrelContact, FollowsTheBandFromElementToElementAndStopsPastTheMuzzle) {
  std::mt19937 rng(9);
  const BandBarrelContact band(Band(false, true), Barrel(), 0.06, Twist());
  const BandBarrelContact rear_only(Band(false, true), Barrel(), 0.06, Twist(), {0, 0});
  EXPECT_EQ(band.SegmentCount(), 2);
  EXPECT_EQ(rear_only.SegmentCount(), 1);
  // Barrel nodes at −0.01, 0.49, 0.99 (State): the band centre is at x_band.
  EXPECT_EQ(band.ActiveSegment({0.0, State(rng, 0.3, false), {}}), 0);
  EXPECT_EQ(band.ActiveSegment({0.0, State(rng, 0.7, false), {}}), 1);
  EXPECT_EQ(rear_only.ActiveSegment({0.0, State(rng, 0.7, false), {}}), 0);  // clamped to its range
  EXPECT_EQ(band.ActiveSegment({0.0, State(rng, 0.995, false), {}}), 1);     // at the muzzle: fading
  EXPECT_EQ(band.ActiveSegment({0.0, State(rng, 1.2, false), {}}), -1);      // gone
}

TEST(BandBarrelContact, PowerIsFrictionPowerPlusTheNormalForcesWork) {
  std::mt19937 rng(10);
  const BandBarrelContact band(Band(false, false), Barrel(), 0.06, Twist());
  int pressed = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> y = State(rng, 0.1 + 0.04 * trial, true);
    const int s = band.ActiveSegment({0.0, y, {}});
    ASSERT_GE(s, 0);
    std::array<NodeWrench<double>, 4> w;
    band.Wrenches(s, 0.0, y, w);
    const auto nodes = band.SegmentNodes(s);
    double power = 0.0;
    for (size_t k = 0; k < 4; ++k) {
      const Kin n = GatherNode(y, nodes[k]);
      power += w[k].f_G.dot(n.v_GN_G) + w[k].m_L.dot(n.w_GN_L);
    }
    std::array<double, 5> ch, plus, minus;
    band.Channels(0.0, y, ch);
    const double dt = 1e-8;
    band.Channels(0.0, Advance(y, dt), plus);
    band.Channels(0.0, Advance(y, -dt), minus);
    const double e_rate = (plus[1] - minus[1]) / (2 * dt);
    const double friction_power = ch[4], normal = ch[0];
    EXPECT_LE(friction_power, 0.0);
    if (std::abs(normal) > 1.0) ++pressed;
    // Central difference in time of e over ±10 ns: truncation ~dt² ë‴ (the band turns at
    // 500 rad/s about an axis ~1e-4 m off, ë‴ ~ 1e-4 · 500³ ≈ 1e4 m/s³: 1e-12 m/s) and
    // round-off 1e-16 · 1 m / 1e-8 s ≈ 1e-8 m/s, times N ≤ 1e5 N: ≤ 1e-3 W; the friction
    // power is ~µ N |s| ≈ 0.1 · 1e4 N · 300 m/s ≈ 3e5 W. Bound 1e-6 of that scale plus 1e-2 W.
    EXPECT_NEAR(band.Power(s, 0.0, y), power, 1e-12 * std::abs(power));  // the audit's hook: same sum
    EXPECT_NEAR(power, friction_power - normal * e_rate, 1e-6 * std::abs(friction_power) + 1e-2) << trial;
  }
  EXPECT_GT(pressed, 5);  // the check saw the band pressed in most trials, not only idle
}

}  // namespace
}  // namespace shotdyn
