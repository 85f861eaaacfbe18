// BandBarrelContact in a whole model under IDA + KLU: a short shot (rod, 4 elements) pushed
// along a free, flexible "barrel" (rod, 10 elements of 0.1 m) by a constant force with a
// sideways component, its band an interference fit on the barrel. During the run the band
// crosses barrel elements (the active segment changes on the fixed pattern), the barrel is
// dragged and pushed sideways by the band (the coupling acts both ways), and the total linear
// momentum of shot + barrel is the applied force times t (action = reaction in the integrated
// system: BDF preserves linear invariants, so only the Newton tolerance separates them).

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "lib/solve/simulate.h"
#include "models/coupling/band_barrel_contact.h"
#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"
#include "support/case_builders.h"
#include "support/rod_barrel.h"

namespace shotdyn {
namespace {

TEST(BandBarrelRun, CrossesBarrelElementsConservingMomentum) {
  const CaseSpec spec = testing::ShotInRodBarrel(1e4, 200.0);
  const NodalForceSpec& push = spec.forces[0];
  ShotModelContents c = BuildShotModel(spec);
  const int barrel_part = 1;
  BandContactParams band;
  band.name = "front";
  band.point = c.mesh.PointAt("shot", 0.15);
  band.clearance_m = -2e-5;  // interference: pressed on both sides from the start
  band.stiffness = 1e8;
  band.damping_n_s_m = 100.0;
  band.tilt_stiffness_n_m_rad = 1e3;
  band.width_m = 0.01;
  band.radius_m = 0.01;
  band.smoothing_m = 2e-6;
  band.friction_axial = 0.1;
  band.friction_circumferential = 0.1;
  band.seat_force_n = 500.0;
  band.slip_velocity_m_s = 0.1;
  auto contact = std::make_unique<BandBarrelContact>(band, testing::RodBarrelPath(c), 0.01, TwistLaw{});
  const BandBarrelContact* view = contact.get();
  c.contributions.push_back(std::move(contact));
  const ShotModel model(std::move(c));

  std::vector<double> times;
  for (int k = 1; k <= 40; ++k) times.push_back(1e-4 * k);
  auto solver = CreateSolver("ida-klu", spec.solver);
  std::set<int> segments;
  double worst_momentum = 0.0, last_t = 0.0, barrel_py = 0.0, barrel_px = 0.0;
  const SolverSummary summary = Simulate(model, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
    segments.insert(view->ActiveSegment({t, y, {}}));
    const Vec3<double> p = ComputeInvariants(model, y).linear_momentum_G;
    worst_momentum = std::max(worst_momentum, (p - Vec3<double>(push.fx_n, push.fy_n, 0.0) * t).norm() / (push.fx_n * t));
    barrel_px = barrel_py = 0.0;
    for (int n = model.GlobalNode(barrel_part, 0); n <= model.GlobalNode(barrel_part, 10); ++n) {
      barrel_px += model.Node(n).mass_kg * y[static_cast<size_t>(StateRow(n, node_offset::kVelocity, 0))];
      barrel_py += model.Node(n).mass_kg * y[static_cast<size_t>(StateRow(n, node_offset::kVelocity, 1))];
    }
    last_t = t;
    return true;
  });
  ASSERT_EQ(summary.reason, TerminationReason::kSuccess) << summary.message;
  EXPECT_NEAR(last_t, 4e-3, 1e-12);
  // The band starts at x = 0.25 m in element 2 and, at ~2e4 m/s², travels ~0.16 m in 4 ms.
  EXPECT_GE(segments.size(), 2u);
  EXPECT_EQ(segments.count(-1), 0u);
  // Momentum: the internal forces (elements, and the contact by action = reaction) cancel
  // identically in the sum of the momentum rows, which is then linear in y′ (Σ m v̇ − F), so each
  // Newton step satisfies it to the linear solve's round-off and BDF carries it exactly:
  // Σ m v − F t is round-off (measured 6e-14 of F t over 8542 steps); 1e-10 would catch an
  // unbalanced reaction as small as 1e-10 of the applied force.
  EXPECT_LT(worst_momentum, 1e-10);
  // Both ways: friction drags the barrel forward (µ N ≈ 0.1 × ≥ 500 N over 4 ms ≥ 0.2 N s) and
  // the sideways push reaches it through the band, by a good part of F_y t = 0.8 N s. (In −y:
  // pushed at its rear, a free uniform rod turns about the point L/6 ahead of its centre,
  // 2L/3 from the pushed end, here 0.133 m; the band at 0.15 m is beyond it and moves
  // the other way.)
  EXPECT_GT(barrel_px, 0.1);
  EXPECT_GT(std::abs(barrel_py), 0.1 * push.fy_n * 4e-3);
}

}  // namespace
}  // namespace shotdyn
