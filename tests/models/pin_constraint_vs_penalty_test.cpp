// A pin as a genuine algebraic constraint (GGL multipliers in IDA) and as a
// stiff penalty spring must give the same whirl motion within the tolerance.
// Also: the constrained pins hold the node exactly, and the spin drive holds its rate.

#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"
#include "support/case_builders.h"

namespace shotdyn {
namespace {

using shotdyn::testing::NodeAt;
using shotdyn::testing::Pin;
using shotdyn::testing::RodCase;

struct Trace {
  std::vector<Vec3<double>> mid, end;
  std::vector<double> drive_rate;
  SolverSummary summary;
};

Trace RunWhirl(PinSpec::Method method) {
  const double omega = 2 * std::numbers::pi * 20.0;
  CaseSpec c = RodCase(10, 1.0, 0.01, 1e-3);
  c.pins.push_back(Pin(0, PinSpec::Mode::kPoint, method));
  c.pins.push_back(Pin(10, PinSpec::Mode::kAxis, method));
  SpinDriveSpec d;
  d.at = NodeAt(0);
  d.spin_rate_rad_s = omega;
  c.drives.push_back(d);
  c.initial.spin_rate_rad_s = omega;
  c.solver.rtol = 1e-7;
  const ShotModel m(c);
  std::vector<double> y0(static_cast<size_t>(m.Size())), yp0(y0.size());
  m.InitialState(0.0, y0, yp0);
  std::vector<double> times;
  for (int i = 1; i <= 200; ++i) times.push_back(i * 1e-3);
  Trace tr;
  tr.summary = CreateSolver("ida-klu", c.solver)
                   ->Solve(m, 0.0, y0, yp0, times, [&](double, std::span<const double> y, std::span<const double>) {
                     tr.mid.push_back(NodePosition(y, 5));
                     tr.end.push_back(NodePosition(y, 10));
                     tr.drive_rate.push_back(NodeSpinRate(y, 0));
                     return true;
                   });
  return tr;
}

TEST(PinMethods, ConstraintAndPenaltyGiveTheSameWhirl) {
  const Trace a = RunWhirl(PinSpec::Method::kConstraint);
  const Trace b = RunWhirl(PinSpec::Method::kPenalty);
  ASSERT_TRUE(a.summary.Succeeded()) << a.summary.message;
  ASSERT_TRUE(b.summary.Succeeded()) << b.summary.message;
  ASSERT_EQ(a.mid.size(), b.mid.size());
  double amp = 0.0, diff = 0.0, end_offset_a = 0.0, end_offset_b = 0.0, rate_err = 0.0;
  for (size_t i = 0; i < a.mid.size(); ++i) {
    amp = std::max(amp, a.mid[i].tail<2>().norm());
    diff = std::max(diff, (a.mid[i] - b.mid[i]).tail<2>().norm());
    end_offset_a = std::max(end_offset_a, a.end[i].tail<2>().norm());
    end_offset_b = std::max(end_offset_b, b.end[i].tail<2>().norm());
    rate_err = std::max(rate_err, std::abs(a.drive_rate[i] / (2 * std::numbers::pi * 20.0) - 1.0));
  }
  std::printf("amplitude %.4g m, constraint-penalty difference %.3g m, end offsets %.3g / %.3g m, drive error %.3g\n",
              amp, diff, end_offset_a, end_offset_b, rate_err);
  // Over 0.2 s (4 revolutions at the critical speed) the mid-span orbit grows to ~1.5× the bow.
  // The penalty support yields ~1e-4 of the element's own deflection (k = 1e4 · 12EI/l³), and
  // the integrators' errors at rtol 1e-7 are ~1e-6 of the amplitude. Measured: 3e-5 of the
  // amplitude; 3e-4 leaves 10× margin and still fails for a wrong support (a free end: O(1)).
  EXPECT_LT(diff, 3e-4 * amp) << "amplitude " << amp;
  // The constraint holds the end on the axis to the solver's algebraic accuracy (atol 1e-9 m);
  // the penalty lets it move slightly, but far less than the motion itself.
  EXPECT_LT(end_offset_a, 1e-8);
  EXPECT_LT(end_offset_b, 1e-3 * amp);
  EXPECT_LT(rate_err, 1e-6);  // the drive holds the spin rate (index-2 constraint, rtol 1e-7)
}

}  // namespace
}  // namespace shotdyn
