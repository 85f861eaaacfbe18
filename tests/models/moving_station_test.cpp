// The moving-station kernel (models/coupling/moving_station.h) and BeamPath
// (models/coupling/beam_path.h): the station lies on the deformed centreline at x_G, is
// continuous (with its slope) from one element to the next, its "rate" is the centreline's
// ∂/∂t at fixed x by finite differences in time along a consistent motion, a force shared
// there has the right resultant, moment and power, and every output's exact Jacobian (AD,
// the station's dependence on the state included) matches finite differences.

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "models/coupling/beam_path.h"
#include "models/coupling/moving_force.h"
#include "models/coupling/moving_station.h"
#include "models/shot/contribution.h"
#include "support/jacobian_check.h"
#include "support/virtual_work_check.h"

namespace shotdyn {
namespace {

using Kin = NodeKinematics<double>;

/// A bent, moving, recoiling three-node beam along x (two elements of 0.5 m): nodes
/// displaced ~1 mm transversely, turned ~2 mrad about y and z (and anything about x), moving
/// axially at −10 m/s with transverse whip of ~1 m/s.
std::array<Kin, 3> RandomBeam(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<Kin, 3> x;
  for (int k = 0; k < 3; ++k)
    x[static_cast<size_t>(k)] = {Vec3<double>(0.5 * k + 1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng)),
                                 Vec3<double>(-10 + 0.1 * u(rng), u(rng), u(rng)),
                                 QuatFromRotationVector(Vec3<double>(u(rng), 2e-3 * u(rng), 2e-3 * u(rng))),
                                 Vec3<double>(5 * u(rng), 2 * u(rng), 2 * u(rng))};
  return x;
}

/// Node state advanced by dt along its own velocities (q̇ = ½ q ⊗ (0, ω_L)), to second order.
Kin Advance(const Kin& n, double dt) {
  Kin m = n;
  m.p_GN_G = n.p_GN_G + dt * n.v_GN_G;
  m.q_GL = QuatMultiply<double>(n.q_GL, QuatFromRotationVector(dt * n.w_GN_L));
  return m;
}

TEST(MovingStation, LiesOnTheCentrelineAtTheStation) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const auto x = RandomBeam(rng);
    for (double s : {0.05, 0.2, 0.37, 0.49}) {
      const double x_G = x[0].p_GN_G(0) + s / 0.5 * (x[1].p_GN_G(0) - x[0].p_GN_G(0));
      const BeamStation<double> st = BeamStationAt<double>(x[0], x[1], x_G);
      // One Newton step from the chord leaves an x error of 4th order in the ~4 mrad slope
      // difference between tangents and chord: (4e-3)⁴ · 0.5 m ≈ 1e-10 m. Bound 1e-9 m.
      EXPECT_NEAR(st.r_G(0), x_G, 1e-9);
      // The point is the element's Hermite curve at that ξ (element_curve.h, independently).
      const Vec3<double> curve =
          x[0].p_GN_G + ElementCurvePoint<double>(st.xi, x[1].p_GN_G - x[0].p_GN_G, QuatNormalized<double>(x[0].q_GL),
                                                  QuatNormalized<double>(x[1].q_GL));
      EXPECT_LT((st.r_G - curve).norm(), 1e-14);
    }
  }
}

TEST(MovingStation, PointAndSlopeAreContinuousAcrossANode) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const auto x = RandomBeam(rng);
    const double x_node = x[1].p_GN_G(0);
    for (double d : {0.0, 1e-7}) {
      const BeamStation<double> before = BeamStationAt<double>(x[0], x[1], x_node - d);
      const BeamStation<double> after = BeamStationAt<double>(x[1], x[2], x_node + d);
      // Both sides reach node b's own point and tangent; across ±0.1 µm the transverse
      // position differs by the slope (≤ 4e-3) times 2e-7 m (≤ 1e-9 m) and the slope by the
      // curvature (~1e-2 /m) times 2e-7 m.
      const double tol_r = d == 0.0 ? 1e-15 : 2e-9, tol_s = d == 0.0 ? 1e-12 : 1e-8;
      EXPECT_LT((before.r_G.tail<2>() - after.r_G.tail<2>()).norm(), tol_r);
      EXPECT_NEAR(before.r_G(0), x_node - d, 1e-12);
      EXPECT_NEAR(after.r_G(0), x_node + d, 1e-12);
      EXPECT_LT((before.slope - after.slope).norm(), tol_s);
    }
  }
}

TEST(MovingStation, RateIsTheCentrelineTimeDerivativeAtFixedX) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const auto x = RandomBeam(rng);
    const double x_G = 0.5 * (x[0].p_GN_G(0) + x[1].p_GN_G(0)) + 0.07;
    const double dt = 1e-6;
    const BeamStation<double> st = BeamStationAt<double>(x[0], x[1], x_G);
    const BeamStation<double> plus = BeamStationAt<double>(Advance(x[0], dt), Advance(x[1], dt), x_G);
    const BeamStation<double> minus = BeamStationAt<double>(Advance(x[0], -dt), Advance(x[1], -dt), x_G);
    const Eigen::Vector2d fd = (plus.r_G.tail<2>() - minus.r_G.tail<2>()) / (2 * dt);
    // Central difference: error ~ dt² × (third time derivative ~ |v|³/L² ≈ 1e3) ≈ 1e-9 m/s,
    // plus round-off 1e-16 × 1 m / 1e-6 s = 1e-10 m/s; bound 1e-7 of the ~1 m/s rate.
    EXPECT_LT((st.rate - fd).norm(), 1e-7);
  }
}

TEST(MovingStation, SharesAForceWithTheRightResultantMomentAndPower) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const auto beam = RandomBeam(rng);
    const std::array<Kin, 2> x{beam[0], beam[1]};
    const double x_G = x[0].p_GN_G(0) + (0.5 + 0.45 * u(rng)) * (x[1].p_GN_G(0) - x[0].p_GN_G(0));
    const BeamStation<double> st = BeamStationAt<double>(x[0], x[1], x_G);
    const Vec3<double> f(1e3 * u(rng), 1e4 * u(rng), 1e4 * u(rng)), m(50 * u(rng), 5 * u(rng), 5 * u(rng));
    std::array<NodeWrench<double>, 2> out{};
    AddAtBeamStation<double>(out, x[0], x[1], st, f, m);
    testing::ExpectVirtualWorkSplit(out, x, f, m, st.r_G, st.v_G, st.w_G);
  }
}

TEST(MovingStation, ExactJacobianIncludingTheStationsDependenceOnTheState) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 27, 1>>;
  std::mt19937 rng(5);
  const Vec3<double> f(2e3, -1e4, 5e3), m(30, -4, 7);
  // Outputs: r (3), v (3), slope (2), rate (2), and the shared wrench (12): 22 rows of 27
  // inputs (two node states and x_G).
  auto evaluate = [&](const auto& s, auto& out) {
    using T = std::decay_t<decltype(s(0))>;
    std::array<NodeKinematics<T>, 2> xs;
    for (int n = 0; n < 2; ++n)
      xs[static_cast<size_t>(n)] = {s.template segment<3>(13 * n), s.template segment<3>(13 * n + 3),
                                    s.template segment<4>(13 * n + 6), s.template segment<3>(13 * n + 10)};
    const BeamStation<T> st = BeamStationAt<T>(xs[0], xs[1], s(26));
    std::array<NodeWrench<T>, 2> w{};
    AddAtBeamStation<T>(w, xs[0], xs[1], st, f.cast<T>(), m.cast<T>());
    out << st.r_G, st.v_G, st.slope, st.rate, w[0].f_G, w[0].m_L, w[1].f_G, w[1].m_L;
  };
  for (int trial = 0; trial < 10; ++trial) {
    const auto beam = RandomBeam(rng);
    Eigen::VectorXd packed(27);
    for (int n = 0; n < 2; ++n)
      packed.segment(13 * n, 13) << beam[static_cast<size_t>(n)].p_GN_G, beam[static_cast<size_t>(n)].v_GN_G,
          beam[static_cast<size_t>(n)].q_GL, beam[static_cast<size_t>(n)].w_GN_L;
    packed(26) = beam[0].p_GN_G(0) + (0.1 + 0.08 * trial) * (beam[1].p_GN_G(0) - beam[0].p_GN_G(0));
    Eigen::Matrix<Ad, 27, 1> ad;
    for (int k = 0; k < 27; ++k) ad(k) = Ad(packed(k), 27, k);
    Eigen::Matrix<Ad, 22, 1> ad_out;
    evaluate(ad, ad_out);
    Eigen::MatrixXd jac(22, 27);
    for (int r = 0; r < 22; ++r) jac.row(r) = ad_out(r).derivatives().transpose();
    auto fd = [&](const Eigen::VectorXd& s, Eigen::VectorXd& out) {
      Eigen::Matrix<double, 27, 1> sf = s;
      Eigen::Matrix<double, 22, 1> o;
      evaluate(sf, o);
      out = o;
    };
    // Central differences with step 1e-7 max(|x|, 1): truncation ~1e-14 × third derivatives,
    // round-off 1e-16 × 1e4 N / 1e-7 ≈ 1e-5 N against a Jacobian of scale ~1e5: 1e-6 holds.
    EXPECT_TRUE(testing::CheckJacobian(fd, packed, jac, 1e-6, 1e-7)) << "trial " << trial;
  }
}

TEST(BeamPath, FindsTheElementUnderAStationAndClampsAtTheEnds) {
  // Four elements of 0.25 m on nodes 3..7, recoiled by −0.1 m.
  std::vector<std::array<int, 2>> elements;
  std::vector<std::array<double, 2>> ref;
  for (int e = 0; e < 4; ++e) {
    elements.push_back({3 + e, 4 + e});
    ref.push_back({0.25 * e, 0.25 * (e + 1)});
  }
  const BeamPath path(elements, ref);
  std::vector<double> y(13 * 8, 0.0);
  for (int n = 3; n <= 7; ++n) y[static_cast<size_t>(StateRow(n, node_offset::kPosition, 0))] = 0.25 * (n - 3) - 0.1;
  EXPECT_EQ(path.FindElement(y, -0.5), 0);   // before the path
  EXPECT_EQ(path.FindElement(y, 0.0), 0);    // [−0.1, 0.15)
  EXPECT_EQ(path.FindElement(y, 0.15), 1);   // exactly on node 4: the element after it
  EXPECT_EQ(path.FindElement(y, 0.149), 0);
  EXPECT_EQ(path.FindElement(y, 0.85), 3);
  EXPECT_EQ(path.FindElement(y, 0.9), 3);    // the last node itself, and beyond
  EXPECT_EQ(path.FindElement(y, 2.0), 3);
  EXPECT_EQ(path.FindElement(y, 0.5, 1, 2), 2);
  EXPECT_EQ(path.FindElement(y, 0.8, 1, 2), 2);  // beyond the range [1, 2]: its last
  EXPECT_EQ(path.FindElement(y, 0.0, 1, 2), 1);
  EXPECT_EQ((path.ElementsMeeting(0.3, 0.6)), (std::array<int, 2>{1, 2}));
  EXPECT_EQ((path.ElementsMeeting(-1.0, 5.0)), (std::array<int, 2>{0, 3}));
}

TEST(MovingForce, ActsOnTheElementUnderItWithAnExactJacobianAndLeavesThePath) {
  std::mt19937 rng(6);
  const auto beam = RandomBeam(rng);  // nodes 0, 1, 2 at x ≈ 0, 0.5, 1.0
  std::vector<double> y(13 * 3, 0.0);
  for (int n = 0; n < 3; ++n) {
    const Kin& k = beam[static_cast<size_t>(n)];
    for (int c = 0; c < 3; ++c) {
      y[static_cast<size_t>(13 * n + c)] = k.p_GN_G(c);
      y[static_cast<size_t>(13 * n + 3 + c)] = k.v_GN_G(c);
      y[static_cast<size_t>(13 * n + 10 + c)] = k.w_GN_L(c);
    }
    for (int c = 0; c < 4; ++c) y[static_cast<size_t>(13 * n + 6 + c)] = k.q_GL(c);
  }
  MovingForceParams p;
  p.force_G = Vec3<double>(10.0, 1e3, -2e3);
  p.x0_m = 0.1;
  p.speed_m_s = 10.0;
  const MovingForce force(p, BeamPath({{0, 1}, {1, 2}}, {{0.0, 0.5}, {0.5, 1.0}}));
  EXPECT_EQ(force.SegmentCount(), 2);
  EXPECT_EQ(force.ActiveSegment({0.0, y, {}}), 0);    // x = 0.1
  EXPECT_EQ(force.ActiveSegment({0.06, y, {}}), 1);   // x = 0.7
  EXPECT_EQ(force.ActiveSegment({0.2, y, {}}), -1);   // x = 2.1: off the path
  EXPECT_EQ(force.ActiveSegment({-0.2, y, {}}), -1);  // x = −1.9: not yet on it
  for (double t : {0.0, 0.06}) {
    const int s = force.ActiveSegment({t, y, {}});
    const auto nodes = force.SegmentNodes(s);
    Eigen::VectorXd packed(26);
    for (int n = 0; n < 2; ++n)
      for (int k = 0; k < 13; ++k) packed(13 * n + k) = y[static_cast<size_t>(13 * nodes[static_cast<size_t>(n)] + k)];
    auto f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      std::vector<double> z = y;
      for (int n = 0; n < 2; ++n)
        for (int k = 0; k < 13; ++k) z[static_cast<size_t>(13 * nodes[static_cast<size_t>(n)] + k)] = v(13 * n + k);
      std::array<double, 12> r;
      force.SegmentResidual(s, {t, z, {}}, r);
      out = Eigen::Map<Eigen::VectorXd>(r.data(), 12);
    };
    std::vector<double> jac(12 * 26);
    force.SegmentJacobian(s, {t, y, {}}, 1.0, jac);
    const Eigen::MatrixXd analytic = Eigen::Map<Eigen::Matrix<double, 12, 26, Eigen::RowMajor>>(jac.data());
    // As the kernel's check: step 1e-7, truncation and round-off far below 1e-6 of the scale.
    EXPECT_TRUE(testing::CheckJacobian(f, packed, analytic, 1e-6, 1e-7)) << "t " << t;
    // The residual subtracts the shared force from the nodes' momentum rows: they sum to −F.
    std::array<double, 12> r;
    force.SegmentResidual(s, {t, y, {}}, r);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(r[static_cast<size_t>(c)] + r[static_cast<size_t>(6 + c)], -p.force_G(c), 1e-12 * p.force_G.norm());
  }
}

TEST(BeamPath, RejectsABrokenPath) {
  EXPECT_THROW(BeamPath({}, {}), std::invalid_argument);
  EXPECT_THROW(BeamPath({{0, 1}, {2, 3}}, {{0, 1}, {1, 2}}), std::invalid_argument);  // gap in nodes
  EXPECT_THROW(BeamPath({{0, 1}}, {{1, 0}}), std::invalid_argument);                  // decreasing x
  EXPECT_THROW(BeamPath({{0, 1}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace shotdyn
