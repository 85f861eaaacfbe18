// The two-piece interface load (models/loads/part_interface.*): links built on
// non-matching meshes, its Jacobian against finite differences, no force under a large
// rigid motion of both parts, action = reaction (forces and moments), the stiffness,
// damping and power law against hand calculations, and the assembled model's Jacobian.

#include "models/loads/part_interface.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "models/loads/part_interface_adjoint.h"
#include "models/loads/part_interface_deformation.h"
#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"
#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

using Kin = NodeKinematics<double>;
using Wrench = NodeWrench<double>;

PartSpec Part(const std::string& name, int elements, double base_x, double length, double d_o, double d_i) {
  PartSpec p;
  p.name = name;
  p.elements = elements;
  p.base_x_m = base_x;
  p.material.youngs_modulus_pa = 210e9;
  p.material.shear_modulus_pa = 210e9 / 2.6;
  p.material.density_kg_m3 = 7850;
  p.sections.push_back({length, d_o, d_i});
  return p;
}

// Outer tube 1 m, 4 elements (nodes every 0.25 m); inner rod 0.8 m from x = 0.1, 5 elements
// (nodes every 0.16 m): no inner node on an outer node, so every link interpolates.
constexpr double kKr = 2e7, kKa = 3e7, kKt = 5e3;  // N/m per m, N/m per m, N m/rad per m

CaseSpec TwoPieceCase(double exponent, double tau, double outer_bow_y = 0.0) {
  CaseSpec c;
  c.source = "<test>";
  c.title = "two-piece";
  c.run.t_end_s = 1.0;
  c.parts.push_back(Part("sabot", 4, 0.0, 1.0, 0.010, 0.006));
  c.parts.push_back(Part("rod", 5, 0.1, 0.8, 0.006, 0.0));
  if (outer_bow_y != 0.0) {
    c.parts[0].bow.shape = BowSpec::Shape::kHalfSine;
    c.parts[0].bow.amplitude_y_m = outer_bow_y;
  }
  InterfaceSpec i;
  i.outer = "sabot";
  i.inner = "rod";
  i.from_x_m = 0.1;
  i.to_x_m = 0.9;
  i.radial_stiffness = kKr;
  i.exponent = exponent;
  i.axial_stiffness = kKa;
  i.torsional_stiffness = kKt;
  i.damping_time_s = tau;
  c.interfaces.push_back(i);
  return c;
}

std::vector<const PartInterfaceLink*> Links(const ShotModel& m) {
  return {m.InterfaceLinks().begin(), m.InterfaceLinks().end()};
}

std::array<Kin, 3> Reference(const ShotModel& m, const PartInterfaceLink& link) {
  std::array<Kin, 3> x;
  for (size_t k = 0; k < 3; ++k) {
    const MeshNode& n = m.Node(link.Nodes()[k]);
    x[k] = {n.p0_GN_G, Vec3<double>::Zero(), n.q0_GL, Vec3<double>::Zero()};
  }
  return x;
}

std::array<Wrench, 3> Eval(const Load& load, const std::array<Kin, 3>& x) {
  std::array<Wrench, 3> w;
  load.Evaluate(0.0, x, w);
  return w;
}

Quat<double> Rotated(const Vec3<double>& theta, const Quat<double>& q) {
  return QuatMultiply<double>(QuatFromRotationVector(theta), q);
}

/// The reference, every node moved by ~1e-4 m, turned by ~1e-3 rad, with random rates, then the
/// whole set turned by a large rotation (so no frame is close to G).
std::array<Kin, 3> RandomState(const ShotModel& m, const PartInterfaceLink& link, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec = [&](double s) { return Vec3<double>(s * n(rng), s * n(rng), s * n(rng)); };
  const Quat<double> big = QuatFromRotationVector(Vec3<double>(2.0, -1.0, 0.7));
  const Mat3<double> r_big = QuatToMatrix<double>(big);
  std::array<Kin, 3> x = Reference(m, link);
  for (auto& k : x) {
    k.p_GN_G = r_big * (k.p_GN_G + vec(1e-4));
    k.q_GL = QuatMultiply<double>(big, Rotated(vec(1e-3), k.q_GL)) * (1.0 + 1e-3 * n(rng));  // not unit: IDA's q is not
    k.v_GN_G = vec(1.0);
    k.w_GN_L = vec(10.0);
  }
  return x;
}

TEST(PartInterface, LinksCoverTheRangeOnNonMatchingMeshes) {
  const ShotModel m(TwoPieceCase(1.0, 0.0));
  const auto links = Links(m);
  ASSERT_EQ(links.size(), 6u);  // inner nodes at 0.1, 0.26, …, 0.9, all in [0.1, 0.9]
  double total = 0.0;
  for (const auto* l : links) total += l->Data().length_m;
  EXPECT_NEAR(total, 0.8, 1e-12);  // Σ l = to − from
  // Inner node 1 at x = 0.26 lies in outer element 1 (0.25..0.5), ξ = 0.01/0.25; tributary 0.16.
  const InterfaceLinkData& d = links[1]->Data();
  EXPECT_EQ(d.nodes[0], m.GlobalNode(1, 1));
  EXPECT_EQ(d.nodes[1], m.GlobalNode(0, 1));
  EXPECT_EQ(d.nodes[2], m.GlobalNode(0, 2));
  EXPECT_NEAR(d.xi, 0.04, 1e-12);
  EXPECT_NEAR(d.length_m, 0.16, 1e-12);
  EXPECT_NEAR(links[0]->Data().length_m, 0.08, 1e-12);
}

TEST(PartInterface, RejectsBadReferences) {
  CaseSpec c = TwoPieceCase(1.0, 0.0);
  c.interfaces[0].outer = "nope";
  EXPECT_THROW(ShotModel{c}, std::invalid_argument);
  c = TwoPieceCase(1.0, 0.0);
  c.interfaces[0].inner = "sabot";
  EXPECT_THROW(ShotModel{c}, std::invalid_argument);
  c = TwoPieceCase(1.0, 0.0);
  std::swap(c.interfaces[0].outer, c.interfaces[0].inner);  // now the 1 m tube is inside the 0.8 m rod
  c.interfaces[0].from_x_m = 0.2;
  c.interfaces[0].to_x_m = 0.8;
  EXPECT_NO_THROW(ShotModel{c});
  c.interfaces[0].from_x_m = 0.0;  // the tube's node at x = 0 lies outside the rod (0.1..0.9)
  c.interfaces[0].to_x_m = 1.0;
  EXPECT_THROW(ShotModel{c}, std::invalid_argument);
  // A range between two nodes of the even mesh: the inner part is meshed with nodes at its
  // ends (BuildPartMesh's required stations), so its links cover exactly [0.55, 0.6].
  c.interfaces[0].from_x_m = 0.55;
  c.interfaces[0].to_x_m = 0.6;
  const ShotModel m{c};
  double covered = 0.0;
  for (const PartInterfaceLink* l : m.InterfaceLinks()) covered += l->Data().length_m;
  EXPECT_NEAR(covered, 0.05, 1e-12);  // tributary lengths sum to to − from (round-off)
}

struct JacCase {
  const char* name;
  double exponent, tau, bow;
};
class InterfaceJacobian : public ::testing::TestWithParam<JacCase> {};

TEST_P(InterfaceJacobian, MatchesFiniteDifferences) {
  const JacCase jc = GetParam();
  const ShotModel m(TwoPieceCase(jc.exponent, jc.tau, jc.bow));
  std::mt19937 rng(7);
  for (const auto* link : Links(m)) {
    const std::array<Kin, 3> x = RandomState(m, *link, rng);
    Eigen::VectorXd x_vec(39);
    for (int k = 0; k < 3; ++k)
      x_vec.segment<13>(13 * k) << x[static_cast<size_t>(k)].p_GN_G, x[static_cast<size_t>(k)].v_GN_G,
          x[static_cast<size_t>(k)].q_GL, x[static_cast<size_t>(k)].w_GN_L;
    auto f = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      std::array<Kin, 3> xs;
      for (int k = 0; k < 3; ++k) {
        auto& a = xs[static_cast<size_t>(k)];
        a.p_GN_G = v.segment<3>(13 * k);
        a.v_GN_G = v.segment<3>(13 * k + 3);
        a.q_GL = v.segment<4>(13 * k + 6);
        a.w_GN_L = v.segment<3>(13 * k + 10);
      }
      const auto w = Eval(*link, xs);
      out.resize(18);
      for (int k = 0; k < 3; ++k) out.segment<6>(6 * k) << w[static_cast<size_t>(k)].f_G, w[static_cast<size_t>(k)].m_L;
    };
    Eigen::MatrixXd jac(18, 39);
    link->Jacobian(0.0, x, jac);
    // Force rows and moment rows separately, each relative to its own largest entry (k l ~ 5e6
    // N/m for forces, ~1e3 for moments). Central differences with h = 1e-8: rounding ε·|f|/h is
    // ~1e-8 relative; truncation is (h/r)² relative for a law that curves on the scale r of the
    // relative displacement, negligible for n = 1, and ~1e-8 for the power laws at r ~ 1e-4 m,
    // hence 1e-7 and 1e-6. A wrong or missing term (geometric, damping, moment arm, Ξ) is
    // ≥ 1e-5 of the scale here.
    for (int block : {0, 3}) {
      auto rows = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
        Eigen::VectorXd all;
        f(v, all);
        out.resize(9);
        for (int k = 0; k < 3; ++k) out.segment<3>(3 * k) = all.segment<3>(6 * k + block);
      };
      Eigen::MatrixXd sub(9, 39);
      for (int k = 0; k < 3; ++k) sub.middleRows<3>(3 * k) = jac.middleRows<3>(6 * k + block);
      EXPECT_TRUE(shotdyn::testing::CheckJacobian(rows, x_vec, sub, jc.exponent == 1.0 ? 1e-7 : 1e-6, 1e-8))
          << link->Name() << (block == 0 ? " force rows" : " moment rows");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, InterfaceJacobian,
                         ::testing::Values(JacCase{"linear", 1.0, 0.0, 0.0}, JacCase{"linear_damped", 1.0, 1e-4, 0.0},
                                           JacCase{"power_damped", 1.5, 1e-4, 0.0}, JacCase{"power3_bowed", 3.0, 1e-4, 2e-3}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ReferenceDerivative (the wrenches' derivative in the link's reference offset d0_L and frame
// c_i, for a bow's sensitivity: models/sensitivity/bow_tangent.h) against central differences
// of the link rebuilt with d0_L ± h dd0, c_i ± h dc, along random directions (|dd0| ~ 1 m per
// unit, |dc| ~ 1), at the Jacobian tests' random states, for every law. Truncation as there:
// (h/r)² with r ~ 1e-4 m the relative displacement for the power laws, ≤ 1e-8 at h = 1e-8;
// none beyond rounding for the linear law in d0, and c_i bends on the scale of 1 rad;
// rounding ε |f| / h ≈ 1e-8 relative. Allowed 1e-7 (n = 1) and 1e-6 of each block's scale,
// as the Jacobian's; a missing term (the damping's rate through c_i, the Bᵀ's dependence on
// c_i) is O(1) of it.
TEST_P(InterfaceJacobian, ReferenceDerivativeMatchesDifferencesOfTheReferenceData) {
  const JacCase jc = GetParam();
  const ShotModel m(TwoPieceCase(jc.exponent, jc.tau, jc.bow));
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double h = 1e-8;
  for (const auto* link : Links(m)) {
    const std::array<Kin, 3> x = RandomState(m, *link, rng);
    const Vec3<double> dd0(nd(rng), nd(rng), nd(rng));
    const Quat<double> dc(nd(rng), nd(rng), nd(rng), nd(rng));
    std::array<Wrench, 3> exact;
    link->ReferenceDerivative(x, dd0, dc, exact);
    auto moved = [&](double sign) {
      InterfaceLinkData d = link->Data();
      d.d0_L += sign * h * dd0;
      d.c_i += sign * h * dc;
      return Eval(PartInterfaceLink(d), x);
    };
    const auto wp = moved(1.0), wm = moved(-1.0);
    double scale_f = 0.0, worst_f = 0.0, scale_m = 0.0, worst_m = 0.0;
    for (size_t k = 0; k < 3; ++k) {
      const Vec3<double> fd_f = (wp[k].f_G - wm[k].f_G) / (2.0 * h), fd_m = (wp[k].m_L - wm[k].m_L) / (2.0 * h);
      scale_f = std::max(scale_f, fd_f.cwiseAbs().maxCoeff());
      scale_m = std::max(scale_m, fd_m.cwiseAbs().maxCoeff());
      worst_f = std::max(worst_f, (exact[k].f_G - fd_f).cwiseAbs().maxCoeff());
      worst_m = std::max(worst_m, (exact[k].m_L - fd_m).cwiseAbs().maxCoeff());
    }
    const double tol = jc.exponent == 1.0 ? 1e-7 : 1e-6;
    std::printf("%s %s: forces %.3e of %.3e, moments %.3e of %.3e\n", jc.name, link->Name().c_str(), worst_f / scale_f,
                scale_f, worst_m / scale_m, scale_m);
    ASSERT_GT(scale_f, 0.0);
    ASSERT_GT(scale_m, 0.0);
    EXPECT_LT(worst_f, tol * scale_f) << link->Name() << " forces: worst " << worst_f << " of " << scale_f;
    EXPECT_LT(worst_m, tol * scale_m) << link->Name() << " moments: worst " << worst_m << " of " << scale_m;
  }
}

// The reference for the adjoint: B = ∂δ/∂z by a forward-AD sweep in 18 directions over the
// deformation map (what PartInterfaceLink::Compute did before the adjoint).
using Ad18 = Eigen::AutoDiffScalar<Eigen::Matrix<double, part_interface::kReducedSize, 1>>;
Eigen::Matrix<double, 4, part_interface::kReducedSize> ForwardAdB(const InterfaceLinkData& data,
                                                                  const part_interface::Reduced<double>& z,
                                                                  Eigen::Vector4d& del) {
  part_interface::Reduced<Ad18> zt;
  for (int j = 0; j < part_interface::kReducedSize; ++j) zt(j) = Ad18(z(j), part_interface::kReducedSize, j);
  const part_interface::Deformations<Ad18> d = part_interface::LinkDeformation<Ad18>(data, zt);
  Eigen::Matrix<double, 4, part_interface::kReducedSize> b;
  for (int k = 0; k < 4; ++k) {
    del(k) = d(k).value();
    b.row(k) = d(k).derivatives().transpose();
  }
  return b;
}

/// A rotation by `angle` about a random axis.
Quat<double> RandomRotation(double angle, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3<double> axis = Vec3<double>(n(rng), n(rng), n(rng)).normalized();
  return QuatFromRotationVector(angle * axis);
}

TEST(PartInterface, AdjointMatchesForwardAd) {
  // g = Bᵀ s from the hand-written backward sweep against B from forward AD, and δ̇ from one
  // directional derivative against B ż, on: the small random states of the Jacobian tests (under
  // a large common rotation, quaternions off unit by ~1e-3); large relative rotations (up to
  // ~3 rad, inner twisted through most of a turn) with quaternions off unit by up to 30 %; each
  // node's quaternion negated (the q_b sign alignment and the ρ hemisphere flip taken the other
  // way: same rotations, so δ unchanged); and states 1e-6 from either branch (q_a·q_b ≈ ±5e-7 and
  // ρ_w ≈ ±5e-7, i.e. relative rotations of π ∓ 1e-6).
  // Tolerance: both are sums of the same products in a different order, so they agree to a few
  // ε of |B| |s| (|B| ~ 1 to 10, ~100 operations deep): 1e-12 relative leaves a margin of ~100.
  std::mt19937 rng(23);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> scale(0.7, 1.3);
  int checked = 0, flipped_b = 0, flipped_rho = 0;
  double worst_g = 0.0, worst_rate = 0.0, worst_delta = 0.0;
  for (const double bow : {0.0, 2e-3}) {
    const ShotModel m(TwoPieceCase(1.5, 1e-4, bow));
    for (const auto* link : Links(m)) {
      const InterfaceLinkData& data = link->Data();
      std::vector<std::array<Kin, 3>> states;
      for (int r = 0; r < 3; ++r) states.push_back(RandomState(m, *link, rng));
      for (int r = 0; r < 3; ++r) {  // large relative rotations, far from unit quaternions
        std::array<Kin, 3> x = RandomState(m, *link, rng);
        x[0].p_GN_G += Vec3<double>(nd(rng), nd(rng), nd(rng)) * 1e-2;
        x[0].q_GL = QuatMultiply<double>(x[0].q_GL, RandomRotation(3.0 * (r + 1) / 3.0, rng)) * scale(rng);
        x[1].q_GL = QuatMultiply<double>(RandomRotation(0.5, rng), x[1].q_GL) * scale(rng);
        x[2].q_GL = QuatMultiply<double>(RandomRotation(1.0, rng), x[2].q_GL) * scale(rng);
        states.push_back(x);
      }
      for (int k = 0; k < 3; ++k) {  // the same states, one quaternion negated
        std::array<Kin, 3> x = states[static_cast<size_t>(3 + k)];
        x[static_cast<size_t>(k)].q_GL = -x[static_cast<size_t>(k)].q_GL;
        states.push_back(x);
      }
      for (const double eps : {1e-6, -1e-6}) {
        std::array<Kin, 3> x = RandomState(m, *link, rng);
        // q_b turned by π − ε relative to q_a (then q̂_a·q̂_b = ±sin(ε/2)), and the inner node turned
        // in its own axes by π − ε from the reference, about an axis near x_L (then ρ_w ≈ sin(ε/2)).
        const Quat<double> qa = QuatNormalized<double>(x[1].q_GL);
        x[2].q_GL = QuatMultiply<double>(RandomRotation(std::numbers::pi - eps, rng), qa) * scale(rng);
        const Vec3<double> axis = Vec3<double>(1.0, 0.1 * nd(rng), 0.1 * nd(rng)).normalized();
        x[0].q_GL = QuatMultiply<double>(m.Node(link->Nodes()[0]).q0_GL, QuatFromRotationVector((std::numbers::pi - eps) * axis));
        states.push_back(x);
      }
      for (const auto& x : states) {
        const part_interface::Reduced<double> z = part_interface::ReducedState<double>(x);
        const part_interface::Reduced<double> zdot = part_interface::ReducedRate<double>(x);
        Eigen::Vector4d del_ref;
        const Eigen::Matrix<double, 4, part_interface::kReducedSize> b = ForwardAdB(data, z, del_ref);
        const adjoint::LinkDeformationTape<double> tape(data, z);
        const Eigen::Vector4d s(1e6 * nd(rng), 1e6 * nd(rng), 1e6 * nd(rng), 1e3 * nd(rng));
        const part_interface::Reduced<double> g = tape.GeneralisedForce(s);
        const part_interface::Reduced<double> g_ref = b.transpose() * s;
        const double g_scale = b.norm() * s.norm();
        worst_g = std::max(worst_g, (g - g_ref).norm() / g_scale);
        EXPECT_LT((g - g_ref).norm(), 1e-12 * g_scale) << link->Name();
        const Eigen::Vector4d rate = part_interface::DeformationRate<double>(data, z, zdot);
        const double rate_scale = b.norm() * zdot.norm();
        worst_rate = std::max(worst_rate, (rate - b * zdot).norm() / rate_scale);
        EXPECT_LT((rate - b * zdot).norm(), 1e-12 * rate_scale) << link->Name();
        // δ: the same operations on doubles (to rounding: Eigen may sum the products in another order).
        worst_delta = std::max(worst_delta, (tape.Deformation() - del_ref).norm() / (1.0 + del_ref.norm()));
        EXPECT_LT((tape.Deformation() - del_ref).norm(), 1e-14 * (1.0 + del_ref.norm())) << link->Name();
        const Quat<double> qa = QuatNormalized<double>(x[1].q_GL), qb = QuatNormalized<double>(x[2].q_GL);
        flipped_b += qa.dot(qb) < 0.0;
        const Quat<double> q_o = part_interface::OuterFrame<double>(data.xi, qa, qb);
        const Quat<double> rho = QuatMultiply<double>(QuatConjugate<double>(q_o),
                                                      QuatMultiply<double>(QuatNormalized<double>(x[0].q_GL), data.c_i));
        flipped_rho += rho(0) < 0.0;
        ++checked;
      }
    }
  }
  // Both branches of both sign choices were exercised.
  EXPECT_GT(flipped_b, checked / 10);
  EXPECT_LT(flipped_b, checked - checked / 10);
  EXPECT_GT(flipped_rho, checked / 10);
  EXPECT_LT(flipped_rho, checked - checked / 10);
  std::cout << "adjoint vs forward AD over " << checked << " states (" << flipped_b << " with q_b flipped, " << flipped_rho
            << " with rho flipped): worst g " << worst_g << ", rate " << worst_rate << ", delta " << worst_delta << " relative\n";
}

TEST(PartInterface, NegatedQuaternionsGiveTheSameLoads) {
  // q and −q are one rotation: δ and the forces are unchanged, the moments too (Ξ(−q)ᵀ ∂U/∂(−q)
  // = Ξ(q)ᵀ ∂U/∂q), whichever branch the sign alignment and the hemisphere flip take.
  const ShotModel m(TwoPieceCase(1.5, 1e-4, 2e-3));
  std::mt19937 rng(5);
  for (const auto* link : Links(m)) {
    const std::array<Kin, 3> x = RandomState(m, *link, rng);
    const auto w = Eval(*link, x);
    for (size_t k = 0; k < 3; ++k) {
      std::array<Kin, 3> xn = x;
      xn[k].q_GL = -xn[k].q_GL;
      const auto wn = Eval(*link, xn);
      for (size_t j = 0; j < 3; ++j) {
        EXPECT_LT((wn[j].f_G - w[j].f_G).norm(), 1e-12 * (1.0 + w[j].f_G.norm())) << link->Name();
        EXPECT_LT((wn[j].m_L - w[j].m_L).norm(), 1e-12 * (1.0 + w[j].m_L.norm())) << link->Name();
      }
    }
  }
}

TEST(PartInterface, NoLoadUnderARigidMotionOfBothParts) {
  // The outer tube bowed, the inner rod straight: the stress-free reference has an offset d0.
  const ShotModel m(TwoPieceCase(1.5, 1e-4, 2e-3));
  const Quat<double> big = QuatFromRotationVector(Vec3<double>(1.3, 2.1, -0.4));  // 2.5 rad
  const Mat3<double> r = QuatToMatrix<double>(big);
  const Vec3<double> t(0.3, -2.0, 5.0), v0(700.0, 3.0, -1.0), w_G(900.0, 20.0, -15.0);  // spin, yaw and pitch rates
  for (const auto* link : Links(m)) {
    std::array<Kin, 3> x = Reference(m, *link);
    for (auto& k : x) {
      k.p_GN_G = r * k.p_GN_G + t;
      k.q_GL = QuatMultiply<double>(big, k.q_GL);
      k.v_GN_G = v0 + w_G.cross(k.p_GN_G);  // rigid-body velocity field
      k.w_GN_L = QuatToMatrix<double>(k.q_GL).transpose() * w_G;
    }
    const auto w = Eval(*link, x);
    // A 1 nm offset would give k l · 1e-9 ≈ 3e-3 N; rounding of ~1 m positions (1e-16 m) and of
    // the rotated frames gives forces of ~1e-8 N, so 1e-6 N is a clean zero.
    for (const auto& wk : w) {
      EXPECT_LT(wk.f_G.norm(), 1e-6) << link->Name();
      EXPECT_LT(wk.m_L.norm(), 1e-6) << link->Name();
    }
    EXPECT_LT(link->Deformation(x).norm(), 1e-14);
  }
}

TEST(PartInterface, ActionEqualsReaction) {
  const ShotModel m(TwoPieceCase(1.5, 1e-4, 2e-3));
  std::mt19937 rng(3);
  for (const auto* link : Links(m)) {
    const std::array<Kin, 3> x = RandomState(m, *link, rng);
    const auto w = Eval(*link, x);
    Vec3<double> f = Vec3<double>::Zero(), m_o = Vec3<double>::Zero(), m_c = Vec3<double>::Zero();
    const Vec3<double> c(0.4, -3.0, 2.0);
    double f_scale = 0, m_scale = 0;
    for (size_t k = 0; k < 3; ++k) {
      const Vec3<double> couple_G = QuatToMatrix<double>(x[k].q_GL) * w[k].m_L;
      f += w[k].f_G;
      m_o += x[k].p_GN_G.cross(w[k].f_G) + couple_G;
      m_c += (x[k].p_GN_G - c).cross(w[k].f_G) + couple_G;
      f_scale = std::max(f_scale, w[k].f_G.norm());
      m_scale = std::max(m_scale, w[k].m_L.norm() + x[k].p_GN_G.norm() * w[k].f_G.norm());
    }
    ASSERT_GT(f_scale, 1.0);  // the state is loaded (≈ 1e-4 m × k l)
    // Exact in exact arithmetic (translation and rotation invariance of U, dashpots on
    // invariant rates); rounding leaves ~1e-15 of the terms' size.
    EXPECT_LT(f.norm(), 1e-12 * f_scale) << link->Name();
    EXPECT_LT(m_o.norm(), 1e-12 * m_scale) << link->Name();
    EXPECT_LT(m_c.norm(), 1e-12 * m_scale) << link->Name();
  }
}

TEST(PartInterface, StiffnessAndDampingMatchTheHandCalculation) {
  const double tau = 1e-4;
  const ShotModel m(TwoPieceCase(1.0, tau));
  const PartInterfaceLink& link = *Links(m)[1];  // inner node at x = 0.26, ξ = 0.04, l = 0.16 m
  const double l = 0.16, xi = 0.04, d = 1e-6;
  // Transverse: inner node moved by d in y and z → F_i = −k_r l d on each; the outer's nodes
  // take the reaction as the consistent nodal loads of a point load on a cubic beam element,
  // h₀₀(ξ) = 1 − 3ξ² + 2ξ³ and h₀₁(ξ) = 3ξ² − 2ξ³ of it.
  const double h00 = 1 - 3 * xi * xi + 2 * xi * xi * xi, h01 = 3 * xi * xi - 2 * xi * xi * xi;
  std::array<Kin, 3> x = Reference(m, link);
  x[0].p_GN_G += Vec3<double>(0, d, -2 * d);
  auto w = Eval(link, x);
  EXPECT_NEAR(w[0].f_G(1), -kKr * l * d, 1e-9 * kKr * l * d);
  EXPECT_NEAR(w[0].f_G(2), 2 * kKr * l * d, 1e-9 * kKr * l * d);
  EXPECT_NEAR(w[1].f_G(1), h00 * kKr * l * d, 1e-9 * kKr * l * d);
  EXPECT_NEAR(w[2].f_G(1), h01 * kKr * l * d, 1e-9 * kKr * l * d);
  // … and the moments h₁₀ L F and h₁₁ L F about z (L = 0.25 m the element, h₁₀ = ξ(1 − ξ)²,
  // h₁₁ = −ξ²(1 − ξ)): a +y force at ξ turns node a positively about z, node b negatively.
  const double big_l = 0.25, h10 = xi * (1 - xi) * (1 - xi), h11 = -xi * xi * (1 - xi);
  EXPECT_NEAR(w[1].m_L(2), h10 * big_l * kKr * l * d, 1e-8 * big_l * kKr * l * d);
  EXPECT_NEAR(w[2].m_L(2), h11 * big_l * kKr * l * d, 1e-8 * big_l * kKr * l * d);
  EXPECT_NEAR(w[0].f_G(0), 0.0, 1e-12 * kKr * l * d);
  // Axial.
  x = Reference(m, link);
  x[0].p_GN_G(0) += d;
  w = Eval(link, x);
  EXPECT_NEAR(w[0].f_G(0), -kKa * l * d, 1e-9 * kKa * l * d);
  EXPECT_NEAR(w[0].f_G.tail<2>().norm(), 0.0, 1e-12 * kKa * l * d);
  // Torsion: the inner node twisted by α about x: moment −k_t l α about its x_L; the outer's
  // two nodes take the reaction (their x moments sum to +k_t l α).
  const double alpha = 1e-3;
  x = Reference(m, link);
  x[0].q_GL = Rotated(Vec3<double>(alpha, 0, 0), x[0].q_GL);
  w = Eval(link, x);
  EXPECT_NEAR(w[0].m_L(0), -kKt * l * alpha, 1e-9 * kKt * l * alpha);
  EXPECT_NEAR(w[1].m_L(0) + w[2].m_L(0), kKt * l * alpha, 1e-9 * kKt * l * alpha);
  EXPECT_LT(w[0].f_G.norm(), 1e-12);
  // Dashpots: relative velocities on the reference geometry, c = τ k l.
  x = Reference(m, link);
  x[0].v_GN_G = Vec3<double>(0.3, 0.0, 0.5);
  x[0].w_GN_L = Vec3<double>(2.0, 0.0, 0.0);
  w = Eval(link, x);
  EXPECT_NEAR(w[0].f_G(0), -tau * kKa * l * 0.3, 1e-9 * tau * kKa * l);
  EXPECT_NEAR(w[0].f_G(2), -tau * kKr * l * 0.5, 1e-9 * tau * kKr * l);
  EXPECT_NEAR(w[0].m_L(0), -tau * kKt * l * 2.0, 1e-9 * tau * kKt * l);
}

TEST(PartInterface, PowerLaw) {
  const double n = 1.7;
  const ShotModel m(TwoPieceCase(n, 0.0));
  const PartInterfaceLink& link = *Links(m)[2];  // inner node at x = 0.42, l = 0.16 m
  const double l = 0.16;
  const Vec3<double> dir = Vec3<double>(0, 3, 4) / 5;  // a diagonal transverse direction
  for (double a : {1e-5, 1e-4, 1e-3}) {
    std::array<Kin, 3> x = Reference(m, link);
    x[0].p_GN_G += a * dir;
    const auto w = Eval(link, x);
    const double f_hand = kKr * l * std::pow(a, n);  // F = k' l |Δ|ⁿ along −Δ on the inner
    EXPECT_NEAR(w[0].f_G.norm(), f_hand, 1e-9 * f_hand);
    EXPECT_NEAR(w[0].f_G.normalized().dot(dir), -1.0, 1e-12);
    // Energy k' l |Δ|ⁿ⁺¹/(n + 1).
    EXPECT_NEAR(link.PotentialEnergy(x), f_hand * a / (n + 1), 1e-9 * f_hand * a);
  }
  // At Δ⊥ = 0 the law and its tangent vanish (n > 1): no NaN from |Δ| at 0.
  std::array<Kin, 3> x = Reference(m, link);
  Eigen::MatrixXd jac(18, 39);
  link.Jacobian(0.0, x, jac);
  EXPECT_TRUE(jac.allFinite());
  const Eigen::Matrix2d k_tt = jac.block<2, 2>(1, 1);
  EXPECT_LT(k_tt.norm(), 1e-12);
}

Eigen::MatrixXd Dense(const CscPattern& p, std::span<const double> values) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(p.Rows(), p.Cols());
  for (CscPattern::Index c = 0; c < p.Cols(); ++c)
    for (auto k = p.ColumnPointers()[static_cast<size_t>(c)]; k < p.ColumnPointers()[static_cast<size_t>(c) + 1]; ++k)
      d(p.RowIndices()[static_cast<size_t>(k)], c) += values[static_cast<size_t>(k)];
  return d;
}

TEST(PartInterface, AssembledJacobianWithInterfaceMatchesFiniteDifferences) {
  CaseSpec c = TwoPieceCase(1.5, 1e-4, 1e-3);
  c.initial.spin_rate_rad_s = 500.0;
  const ShotModel m(c);
  std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size());
  m.InitialState(0.0, y, yp);
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int i = 0; i < m.Size(); ++i) {
    const auto kind = m.Kinds()[static_cast<size_t>(i)];
    y[static_cast<size_t>(i)] += (kind == ComponentKind::kPosition ? 1e-4 : kind == ComponentKind::kOrientation ? 1e-3 : 1.0) * nd(rng);
  }
  const auto nnz = static_cast<size_t>(m.JacobianPattern().NonZeros());
  std::vector<double> j0(nnz);
  ASSERT_EQ(m.Jacobian(0.0, y, yp, 0.0, j0), EvalStatus::kOk);
  const Eigen::MatrixXd dfdy = Dense(m.JacobianPattern(), j0);
  auto res = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    out.resize(m.Size());
    (void)m.Residual(0.0, std::span<const double>(v.data(), static_cast<size_t>(v.size())), yp,
                     std::span<double>(out.data(), static_cast<size_t>(out.size())));
  };
  // As the single-part assembled check (tests/models/shot_model_test.cpp): relative to the
  // largest (axial element) entry; the interface entries (k l ~ 5e6) are 1e-3 of it, so an
  // interface block missing from the pattern would exceed the tolerance by 1e4.
  EXPECT_TRUE(shotdyn::testing::CheckJacobian(res, Eigen::Map<const Eigen::VectorXd>(y.data(), m.Size()), dfdy, 1e-7, 1e-7));
}


TEST(PartInterface, FreeTwoPieceShotConservesMomentum) {
  // A free spinning two-piece shot (no pins or drives) whose core starts with a transverse
  // velocity relative to the tube: the interface (and the elements) exchange momentum
  // between the parts, and nothing else acts.
  CaseSpec c = TwoPieceCase(1.0, 1e-4, 1e-3);
  c.initial.spin_rate_rad_s = 300.0;
  const ShotModel m(c);
  std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size()), d(y.size()), r(y.size());
  m.InitialState(0.0, y, yp);
  for (int n = m.GlobalNode(1, 0); n < m.NodeCount(); ++n) y[static_cast<size_t>(13 * n + 4)] += 0.2;  // core v_y
  ASSERT_TRUE(m.RateDiagonal(d));
  std::vector<double> zero(y.size(), 0.0);
  ASSERT_EQ(m.Residual(0.0, y, zero, r), EvalStatus::kOk);
  for (size_t i = 0; i < y.size(); ++i) yp[i] = -r[i] / d[i];  // consistent y' (no multipliers)
  const ShotInvariants inv0 = ComputeInvariants(m, y);
  SolverOptions opt;
  opt.rtol = 1e-8;
  auto solver = CreateSolver("ida-klu", opt);
  ShotInvariants inv1;
  double max_core_offset = 0.0;
  const std::vector<double> times = {0.005, 0.01, 0.02};
  const SolverSummary s = solver->Solve(m, 0.0, y, yp, times, [&](double, std::span<const double> yt, std::span<const double>) {
    inv1 = ComputeInvariants(m, yt);
    max_core_offset = std::max(max_core_offset, std::abs(NodePosition(yt, m.GlobalNode(1, 2))(1) - m.Node(m.GlobalNode(1, 2)).p0_GN_G(1)));
    return true;
  });
  ASSERT_TRUE(s.Succeeded()) << s.message;
  ASSERT_GT(max_core_offset, 1e-4);  // the core did move (0.2 m/s for a few ms)
  const double p_scale = m.TotalMass_kg() * 0.2;
  // Σ m v is a linear invariant: Σ F = 0 identically (interface by construction, elements by
  // translation invariance), and BDF with a direct linear solve keeps linear invariants to
  // rounding whatever the step; 1e-10 of the momentum exchanged leaves room for ~1e4 steps of
  // 1e-16 rounding on ~1e3 N forces.
  EXPECT_LT((inv1.linear_momentum_G - inv0.linear_momentum_G).norm(), 1e-10 * p_scale);
  // H is quadratic, so BDF keeps it only to its local error (∝ rtol); the interface's moments
  // balance exactly (ActionEqualsReaction), so H drifts only at the integrator's level:
  // 1e-6 of the spin's angular momentum at rtol 1e-8.
  EXPECT_LT((inv1.angular_momentum_G - inv0.angular_momentum_G).norm(), 1e-6 * inv0.angular_momentum_G.norm());
}

}  // namespace
}  // namespace shotdyn
