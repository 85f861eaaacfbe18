// RiflingBarrelCoupling (models/coupling/rifling_barrel_coupling.h): the engraved band's
// rifling with the grooves cut in a flexible, recoiling barrel. Checked on the 30 mm round in
// its test barrel (tests/data/cases/good/rifled_30mm_barrel.toml), at a state where the shot
// travels and spins against a recoiling, whirling barrel:
//   - Newton's third law: the barrel's wrench, gathered from its two nodes, is minus the
//     shot's: no net force, and its moment about x_G through the band centre is −T;
//   - against the rigid-bore coupling (models/loads/rifling_coupling.h, other code): with the
//     barrel at rest in its reference place the shot's wrench is RiflingCoupling's;
//   - the exact Jacobian, as one contribution, against central differences;
//   - in a run (a short rod pushed along a free "barrel" rod with only the rifling between
//     them): the barrel's axial angular momentum is minus the shot's at every output (the
//     coupling is internal, a push along x has no moment about x), and the energy audit closes.

#include "models/coupling/rifling_barrel_coupling.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "lib/solve/simulate.h"
#include "models/energy/energy_balance.h"
#include "models/loads/material_point.h"
#include "models/loads/rifling_coupling.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"
#include "support/case_builders.h"
#include "support/contribution_check.h"
#include "support/rod_barrel.h"

namespace shotdyn {
namespace {

CaseSpec RifledBarrelCase() {
  return ReadCaseFile(std::string(SHOTDYN_TEST_DATA_DIR) + "/cases/good/rifled_30mm_barrel.toml", SolverNames());
}

/// The model's initial state with the shot 0.5 m down the bore at 600 m/s, spinning at 70 %
/// of the grooves' rate plus small random motions; the barrel recoiling at 3 m/s, whirling
/// and rolling (or, with `barrel_at_rest`, in its reference place at rest).
std::vector<double> MovingState(const ShotModel& model, bool barrel_at_rest) {
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double k = 2.0 * M_PI / (50.0 * 0.030);  // the twist rate at the origin [rad/m]
  for (int node = 0; node < model.Mesh().StateNodeCount(); ++node) {
    const bool shot = node < model.NodeCount();
    if (!shot && barrel_at_rest) {
      const NodeKinematics<double> ref = model.ReferenceKinematics(node);
      for (int c = 0; c < 3; ++c) {
        y[static_cast<size_t>(StateRow(node, node_offset::kPosition, c))] = ref.p_GN_G(c);
        y[static_cast<size_t>(StateRow(node, node_offset::kVelocity, c))] = 0.0;
        y[static_cast<size_t>(StateRow(node, node_offset::kAngularVelocity, c))] = 0.0;
      }
      for (int c = 0; c < 4; ++c) y[static_cast<size_t>(StateRow(node, node_offset::kOrientation, c))] = ref.q_GL(c);
      continue;
    }
    auto at = [&](int offset, int c) -> double& { return y[static_cast<size_t>(StateRow(node, offset, c))]; };
    if (shot) at(node_offset::kPosition, 0) += 0.5;
    for (int c = 0; c < 3; ++c) {
      at(node_offset::kPosition, c) += 1e-5 * u(rng);
      at(node_offset::kVelocity, c) += (c == 0 ? (shot ? 600.0 : -3.0) : 0.0) + 0.3 * u(rng);
      at(node_offset::kAngularVelocity, c) += (shot && c == 0 ? 0.7 * k * 600.0 : 0.0) + 5.0 * u(rng);
    }
    for (int c = 0; c < 4; ++c) at(node_offset::kOrientation, c) += 1e-4 * u(rng);
  }
  return y;
}

struct GWrench {
  Vec3<double> f = Vec3<double>::Zero();
  Vec3<double> m_about_c = Vec3<double>::Zero();  // about the band centre c, in G
};

/// Nodes [from, from + 2) of the segment's wrenches, as one force and moment about c (G).
GWrench Sum(const std::array<NodeWrench<double>, 4>& w, const std::array<int, 4>& nodes, size_t from,
            std::span<const double> y, const Vec3<double>& c) {
  GWrench s;
  for (size_t k = from; k < from + 2; ++k) {
    const NodeKinematics<double> x = GatherNode(y, nodes[k]);
    s.f += w[k].f_G;
    s.m_about_c += QuatToMatrix<double>(QuatNormalized<double>(x.q_GL)) * w[k].m_L + (x.p_GN_G - c).cross(w[k].f_G);
  }
  return s;
}

TEST(RiflingBarrel, BarrelReactionIsMinusTheShotsWrench) {
  const CaseSpec spec = RifledBarrelCase();
  const ShotModel model(spec);
  ASSERT_EQ(model.BarrelRifling().size(), 1u);
  const RiflingBarrelCoupling& rifling = *model.BarrelRifling()[0];
  const std::vector<double> y = MovingState(model, false);
  const int s = rifling.ActiveSegment({0.0, y, {}});
  ASSERT_GE(s, 0);
  std::array<NodeWrench<double>, 4> w;
  rifling.Wrenches(s, 0.0, y, w);
  const auto nodes = rifling.SegmentNodes(s);
  const BandSpec& band = spec.bands[0];  // "driving", the engraved band
  const MaterialPoint mp = model.PointAt(band.part, band.station_m, band.offset_y_m, band.offset_z_m);
  const Vec3<double> c = MaterialPointKinematics<double>(mp, GatherNode(y, mp.nodes[0]), GatherNode(y, mp.nodes[1])).r_G;
  const GWrench shot = Sum(w, nodes, 0, y, c), barrel = Sum(w, nodes, 2, y, c);
  const double torque = rifling.Torque(0.0, y);
  std::printf("rifling torque on the shot %.9g N m (about x_G: %.9g), barrel's roll reaction %.9g N m\n", torque,
              shot.m_about_c(0), barrel.m_about_c(0));
  // The slip here is 30 % of the grooves' rate (~750 rad/s) times J/τ: a torque of kN m.
  ASSERT_GT(std::abs(torque), 100.0);
  // The shot's moment about x_G through c is the torque T (the force −T k x_G passes through c).
  EXPECT_NEAR(shot.m_about_c(0), torque, 1e-12 * std::abs(torque));
  // Third law, from the barrel nodes' own wrenches (the station's sharing, the nodes' local
  // axes): round-off of sums of O(T) terms, 1e-12 of T.
  EXPECT_NEAR(barrel.m_about_c(0), -torque, 1e-12 * std::abs(torque));
  const double f_scale = std::abs(torque) * 2.0 * M_PI / (50.0 * 0.030) * 2.0;  // |T k|, k below twice its start value
  EXPECT_LT((shot.f + barrel.f).norm(), 1e-12 * f_scale);
  EXPECT_LT((shot.m_about_c + barrel.m_about_c).norm(), 1e-12 * std::abs(torque));
}

TEST(RiflingBarrel, MatchesTheRigidBoreCouplingWithTheBarrelAtRest) {
  const CaseSpec spec = RifledBarrelCase();
  const ShotModel model(spec);
  const RiflingBarrelCoupling& rifling = *model.BarrelRifling()[0];
  const std::vector<double> y = MovingState(model, true);
  const int s = rifling.ActiveSegment({0.0, y, {}});
  ASSERT_GE(s, 0);
  std::array<NodeWrench<double>, 4> w;
  rifling.Wrenches(s, 0.0, y, w);
  // The rigid bore's coupling on the same point, twist law and coefficient (stations in G:
  // the barrel at rest in place has its reference x there).
  const BandSpec& band = spec.bands[0];  // "driving", the engraved band
  const MaterialPoint mp = model.PointAt(band.part, band.station_m, band.offset_y_m, band.offset_z_m);
  const RiflingCoupling rigid("driving", mp, TwistLaw::FromSpec(spec.rifling, spec.bore),
                              model.PolarInertia_kg_m2() / spec.rifling.coupling_time_s, spec.bore.muzzle_x_m, 0.010);
  std::array<NodeKinematics<double>, 2> x{GatherNode(y, mp.nodes[0]), GatherNode(y, mp.nodes[1])};
  std::array<NodeWrench<double>, 2> wr;
  rigid.Evaluate(0.0, x, wr);
  const double scale = wr[0].m_L.norm() + wr[1].m_L.norm();
  ASSERT_GT(scale, 100.0);
  // The barrel's own rate is zero and its twist stations are G's, so the two agree to round-off.
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_LT((w[k].f_G - wr[k].f_G).norm(), 1e-11 * scale * 10.0) << k;
    EXPECT_LT((w[k].m_L - wr[k].m_L).norm(), 1e-11 * scale) << k;
  }
}

TEST(RiflingBarrel, JacobianIsExact) {
  const CaseSpec spec = RifledBarrelCase();
  const ShotModel model(spec);
  const RiflingBarrelCoupling& r = *model.BarrelRifling()[0];
  const std::vector<double> y = MovingState(model, false);
  const std::vector<double> yp(y.size(), 0.0);
  ShotModelContents c = BuildShotModel(spec);
  std::unique_ptr<Contribution> alone;
  for (auto& contribution : c.contributions)
    if (contribution.get() == static_cast<const Contribution*>(c.views.barrel_rifling[0])) alone = std::move(contribution);
  ASSERT_TRUE(alone);
  (void)r;
  EXPECT_TRUE(testing::ContributionJacobianMatches(std::move(alone), model.Size(), model.Mesh().StateNodeCount(), 0.0, y, yp));
}

/// Σ (p × m v)_x + (R_GL I ω)_x over nodes [first, last] [kg m²/s].
double AxialAngularMomentum(const ShotModel& model, std::span<const double> y, int first, int last) {
  double h = 0.0;
  for (int n = first; n <= last; ++n) {
    const NodeKinematics<double> x = GatherNode(y, n);
    const MeshNode& node = model.Node(n);
    h += x.p_GN_G.cross(node.mass_kg * x.v_GN_G)(0) +
         (QuatToMatrix<double>(x.q_GL) * node.inertia_L_kg_m2.cwiseProduct(x.w_GN_L))(0);
  }
  return h;
}

TEST(RiflingBarrel, RunSpinsTheBarrelOppositeToTheShotAndTheAuditCloses) {
  CaseSpec spec = testing::ShotInRodBarrel(1e4);
  spec.solver.rtol = 1e-8;
  ShotModelContents c = BuildShotModel(spec);
  TwistLaw twist;
  twist.k_origin_rad_m = twist.k_muzzle_rad_m = 2.0 * M_PI / (20.0 * 0.02);  // 20 calibres per turn
  double j = 0.0;
  for (const MeshNode& n : c.mesh.Parts()[0].nodes) j += n.inertia_L_kg_m2(0);
  // τ = 1e-5 s: ω lags the grooves by τ ω̇ ≈ 0.3 rad/s at ω̇ = k a ≈ 3e4 rad/s².
  auto coupling = std::make_unique<RiflingBarrelCoupling>("band", c.mesh.PointAt("shot", 0.1), twist, j / 1e-5, 0.01,
                                                          testing::RodBarrelPath(c));
  c.views.barrel_rifling.push_back(coupling.get());
  c.contributions.push_back(std::move(coupling));
  const ShotModel model(std::move(c));
  const EnergyAuditSystem audit(model);
  EnergyAuditLog log(audit, "");
  std::vector<double> times;
  for (int k = 1; k <= 40; ++k) times.push_back(1e-4 * k);
  auto solver = CreateSolver("ida-klu", spec.solver);
  const int shot_last = model.GlobalNode(0, 4), barrel_first = model.GlobalNode(1, 0), barrel_last = model.GlobalNode(1, 10);
  double worst = 0.0, h_shot = 0.0, h_barrel = 0.0;
  const SolverSummary summary = Simulate(audit, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
    log.Observe(t, y);
    h_shot = AxialAngularMomentum(model, y, 0, shot_last);
    h_barrel = AxialAngularMomentum(model, y, barrel_first, barrel_last);
    worst = std::max(worst, std::abs(h_shot + h_barrel));
    return true;
  });
  ASSERT_EQ(summary.reason, TerminationReason::kSuccess) << summary.message;
  const EnergyAuditResults r = log.Finish(std::nullopt);
  std::printf("after 4 ms: H_x shot %.9g, barrel %.9g kg m²/s, worst |sum| %.3g; audit residual %.3g of Σ|W|\n", h_shot,
              h_barrel, worst, r.max_residual_rel);
  // The shot spins up with the grooves: H ≈ J k v, v ≈ 2e4 m/s² × 4 ms = 80 m/s, J k v ≈ 3e-2.
  EXPECT_GT(h_shot, 1e-2);
  // Third law integrated: H_x of shot + barrel stays zero. Nothing pushes sideways, so both
  // stay on the axis (p × m v has no x part) and H_x = Σ (R I ω)_x, the sum of the ω_x rows'
  // states, in which the coupling's internal torques cancel identically: BDF carries it to
  // round-off (measured 5e-17 kg m²/s, 2e-15 of H_shot); 1e-10 would catch a reaction
  // missing 1e-10 of the grooves' torque.
  EXPECT_LT(worst, 1e-10 * h_shot);
  // The audit: the rifling's work −(J/τ) s² on both sides closes the balance to the
  // integration error, 1e-6 at rtol 1e-8 (the fired rounds' 1e-4 at rtol 1e-6 and 1e-7, scaled).
  EXPECT_LT(r.max_residual_rel, 1e-6);
}

}  // namespace
}  // namespace shotdyn
