// Loads between nodes (models/loads/material_point.h): a point carried by its element is
// exact under rigid motion, continuous across a node, shares its force between the nodes
// so that the resultant, the moment and the power are those of the force at the point, and
// a band on it has an exact Jacobian. On the assembled model, a band's point moves
// continuously with its station whatever the mesh, and stations given by x become nodes.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "models/contact/band_contact.h"
#include "models/loads/material_point.h"
#include "models/shot/shot_model.h"
#include "support/case_builders.h"
#include "support/jacobian_check.h"
#include "support/virtual_work_check.h"

namespace shotdyn {
namespace {

using Kin = NodeKinematics<double>;

/// Two nodes of a straight element of length l along x, moved and turned rigidly by (p, q)
/// and moving rigidly with (v, ω_G).
std::array<Kin, 2> RigidElement(double l, const Vec3<double>& p, const Quat<double>& q, const Vec3<double>& v,
                                const Vec3<double>& w_G) {
  const Mat3<double> r = QuatToMatrix<double>(q);
  std::array<Kin, 2> x;
  for (int k = 0; k < 2; ++k) {
    const Vec3<double> arm = r * Vec3<double>(k * l, 0, 0);
    x[static_cast<size_t>(k)] = {p + arm, v + w_G.cross(arm), q, r.transpose() * w_G};
  }
  return x;
}

TEST(MaterialPoint, ExactUnderRigidMotion) {
  const Quat<double> q = QuatFromRotationVector(Vec3<double>(0.3, -0.2, 0.5));
  const Vec3<double> p(1, 2, 3), v(400, -2, 1), w(900, 3, -4);
  const double l = 0.02;
  const auto x = RigidElement(l, p, q, v, w);
  for (double xi : {0.0, 0.3, 0.77, 1.0}) {
    MaterialPoint mp;
    mp.nodes = {0, 1};
    mp.xi = xi;
    mp.on_element = true;
    mp.offset_L = Vec3<double>(0, 2e-4, -1e-4);
    const BodyPoint<double> pt = MaterialPointKinematics<double>(mp, x[0], x[1]);
    const Vec3<double> arm = QuatToMatrix<double>(q) * Vec3<double>(xi * l, 2e-4, -1e-4);
    // Rigid motion is reproduced to round-off (1e-13 of the 1 m position, 400 m/s speed).
    EXPECT_LT((pt.r_G - (p + arm)).norm(), 1e-13) << xi;
    EXPECT_LT((pt.v_G - (v + w.cross(arm))).norm(), 1e-10) << xi;
    EXPECT_LT((pt.w_G - w).norm(), 1e-10) << xi;
    EXPECT_LT((pt.R_GL - QuatToMatrix<double>(q)).norm(), 1e-14) << xi;
  }
}

/// A deformed, moving two-element chain a–b–c at random.
std::array<Kin, 3> RandomChain(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<Kin, 3> x;
  for (int k = 0; k < 3; ++k)
    x[static_cast<size_t>(k)] = {Vec3<double>(0.05 * k + 1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng)),
                                 Vec3<double>(300 + u(rng), u(rng), u(rng)),
                                 QuatFromRotationVector(Vec3<double>(2 * u(rng), 0.02 * u(rng), 0.02 * u(rng))),
                                 Vec3<double>(500 * u(rng), 5 * u(rng), 5 * u(rng))};
  return x;
}

TEST(MaterialPoint, ContinuousAcrossANode) {
  std::mt19937 rng(3);
  const auto x = RandomChain(rng);
  MaterialPoint end_of_ab{{0, 1}, 1.0, true, Vec3<double>(0, 3e-4, 1e-4)};
  MaterialPoint start_of_bc{{1, 2}, 0.0, true, Vec3<double>(0, 3e-4, 1e-4)};
  MaterialPoint on_b{{1, 1}, 0.0, false, Vec3<double>(0, 3e-4, 1e-4)};
  const BodyPoint<double> p1 = MaterialPointKinematics<double>(end_of_ab, x[0], x[1]);
  const BodyPoint<double> p2 = MaterialPointKinematics<double>(start_of_bc, x[1], x[2]);
  const BodyPoint<double> p3 = MaterialPointKinematics<double>(on_b, x[1], x[1]);
  // All three are node b's own point: equal to round-off.
  for (const BodyPoint<double>* p : {&p2, &p3}) {
    EXPECT_LT((p1.r_G - p->r_G).norm(), 1e-15);
    EXPECT_LT((p1.v_G - p->v_G).norm(), 1e-11);
    EXPECT_LT((p1.w_G - p->w_G).norm(), 1e-11);
    EXPECT_LT((p1.R_GL - p->R_GL).norm(), 1e-14);
  }
}

TEST(MaterialPoint, SharesAForceWithTheRightResultantMomentAndPower) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const auto chain = RandomChain(rng);
    const std::array<Kin, 2> x{chain[0], chain[1]};
    MaterialPoint mp{{0, 1}, 0.5 + 0.5 * u(rng), true, Vec3<double>(0, 2e-4 * u(rng), 2e-4 * u(rng))};
    const BodyPoint<double> pt = MaterialPointKinematics<double>(mp, x[0], x[1]);
    const Vec3<double> f(1e3 * u(rng), 1e4 * u(rng), 1e4 * u(rng)), m(50 * u(rng), 5 * u(rng), 5 * u(rng));
    std::array<NodeWrench<double>, 2> out{};
    AddAtMaterialPoint<double>(out, mp, x[0], x[1], pt, f, m);
    testing::ExpectVirtualWorkSplit(out, x, f, m, pt.r_G, pt.v_G, pt.w_G);
  }
}

TEST(MaterialPoint, BandOnAnElementHasAnExactJacobian) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BoreSpec b;
  b.present = true;
  b.radius_m = 0.06;
  b.muzzle_x_m = 5.0;
  BandContactParams p;
  p.name = "front";
  p.clearance_m = 1e-4;
  p.stiffness = 1e9;
  p.width_m = 0.02;
  p.radius_m = 0.06;
  p.smoothing_m = 2e-5;
  p.damping_n_s_m = 1e3;
  p.tilt_stiffness_n_m_rad = 1e5;
  p.friction_axial = 0.1;
  p.friction_circumferential = 0.15;
  p.seat_force_n = 2e3;
  p.slip_velocity_m_s = 1.0;
  p.point = {{0, 1}, 0.37, true, Vec3<double>(0, 2e-5, -1e-5)};
  const BandContact band(p, std::make_shared<RigidBore>(b));
  for (int trial = 0; trial < 10; ++trial) {
    auto chain = RandomChain(rng);
    // Both nodes 0.1 mm off the axis (inside the clearance ± 60 µm): the band straddles contact.
    for (auto& n : chain) n.p_GN_G.tail<2>() = Vec3<double>(0, 1.0 + 0.6 * u(rng), 0.3 * u(rng)).tail<2>() * 1e-4;
    const std::array<Kin, 2> x{chain[0], chain[1]};
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(12, 26);
    static_cast<const Load&>(band).Jacobian(0.0, x, jac);
    Eigen::VectorXd packed(26);
    for (int n = 0; n < 2; ++n)
      packed.segment(13 * n, 13) << x[static_cast<size_t>(n)].p_GN_G, x[static_cast<size_t>(n)].v_GN_G,
          x[static_cast<size_t>(n)].q_GL, x[static_cast<size_t>(n)].w_GN_L;
    auto f = [&](const Eigen::VectorXd& s, Eigen::VectorXd& out) {
      std::array<Kin, 2> xs;
      for (int n = 0; n < 2; ++n)
        xs[static_cast<size_t>(n)] = {s.segment<3>(13 * n), s.segment<3>(13 * n + 3), s.segment<4>(13 * n + 6),
                                      s.segment<3>(13 * n + 10)};
      std::array<NodeWrench<double>, 2> ws;
      static_cast<const Load&>(band).Evaluate(0.0, xs, ws);
      out.resize(12);
      out << ws[0].f_G, ws[0].m_L, ws[1].f_G, ws[1].m_L;
    };
    // Step 1e-7 of max(|x|, 1) ≤ 1e-7 m, inside the 20 µm smoothing: central differences
    // are good to ~1e-6 of the Jacobian's scale.
    EXPECT_TRUE(testing::CheckJacobian(f, packed, jac, 1e-5, 1e-7));
  }
}

/// A 0.5 m rod meshed with `elements`, with a band at `station` and a pin by x.
CaseSpec RodWithBand(int elements, double station) {
  CaseSpec c = testing::RodCase(elements, 0.5, 0.02, 1e-3);
  c.bore.present = true;
  c.bore.radius_m = 0.0101;
  c.bore.muzzle_x_m = 5.0;
  BandSpec band;
  band.name = "b";
  band.part = "rod";
  band.station_m = station;
  band.clearance_m = 1e-4;
  band.stiffness = 1e8;
  band.width_m = 0.01;
  c.bands.push_back(band);
  return c;
}

TEST(MaterialPoint, BandMovesContinuouslyWithItsStationOnAnyMesh) {
  // On a bowed rod, the band centre's reference position follows the station smoothly
  // through the node at 0.3 m of a 10-element mesh (and 7 elements: no node there). The
  // old nearest-node rigid lever jumped by the bow's slope change at the half-way points.
  for (int elements : {10, 7}) {
    std::vector<Vec3<double>> r;
    const double ds = 1e-4;
    for (int k = -30; k <= 30; ++k) {
      const ShotModel model(RodWithBand(elements, 0.3 + k * ds));
      const BandContact& band = *model.Bands()[0];
      const MaterialPoint& mp = band.Params().point;
      r.push_back(MaterialPointKinematics<double>(mp, model.ReferenceKinematics(mp.nodes[0]),
                                                  model.ReferenceKinematics(mp.nodes[1]))
                      .r_G);
    }
    for (size_t k = 1; k + 1 < r.size(); ++k) {
      // Axial spacing is the station step to the bow's cos θ ≈ 1 − 2e-5 (θ = π a/L = 6 mrad):
      // within 1e-4 ds. The transverse second difference is a smooth curve's, κ ds² ≈
      // 0.04 · 1e-8 = 4e-10 m (plus the C¹ Hermite curve's small curvature step at a node),
      // under 2e-9 m; a nearest-node lever switching nodes jumps by ≈ κ (l/2)²/2 ≈ 1e-5 m.
      EXPECT_NEAR(r[k + 1](0) - r[k](0), ds, 1e-4 * ds) << elements << " " << k;
      EXPECT_LT(std::abs(r[k + 1](1) - 2 * r[k](1) + r[k - 1](1)), 2e-9) << elements << " " << k;
    }
  }
}

TEST(MaterialPoint, StationsGivenByXBecomeNodes) {
  CaseSpec c = testing::RodCase(10, 1.0);
  PinSpec pin;
  pin.at.part = "rod";
  pin.at.x_m = 0.237;
  pin.mode = PinSpec::Mode::kPoint;
  pin.method = PinSpec::Method::kPenalty;
  c.pins.push_back(pin);
  const ShotModel model(c);
  const PartMesh& mesh = model.Parts()[0];
  EXPECT_EQ(mesh.ElementCount(), 10);  // the split takes no extra element
  const int node = mesh.NearestNode(0.237);
  // The node sits at the station to round-off of the 1 m part.
  EXPECT_NEAR(mesh.nodes[static_cast<size_t>(node)].station_m, 0.237, 1e-15);
  // Elements stay near the uniform 0.1 m: the two intervals share them by length.
  for (const BeamElementData& e : mesh.elements) EXPECT_LT(e.stiffness.length_m, 0.13);
}

}  // namespace
}  // namespace shotdyn
