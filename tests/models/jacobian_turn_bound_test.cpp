// IDA's turn bound on its held Newton matrix (SolverOptions::jacobian_max_turn_rad,
// solvers/ida/refreshing_newton.h). The matrix is assembled in gun axes, so on a spinning rod
// a matrix IDA keeps over many steps turns against the current one and Newton fails until IDA
// rebuilds it (issue 17). With the bound those failures must go, the answer must stay the
// same within the tolerance, and a shot that does not turn must not be touched at all.
// Here because it needs the shot models (tests/solvers links only the solvers).

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"
#include "support/dae_component.h"

namespace shotdyn {
namespace {

using testing::ComponentIndex;

CaseSpec Case(const std::string& file, std::vector<CaseOverride> overrides) {
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/" + file, SolverNames(), overrides);
}

struct TurnRun {
  SolverSummary summary;
  std::vector<double> end;  // the state at the last output
};

TurnRun Solve(const DaeSystem& system, SolverOptions options, double t_end) {
  std::vector<double> y(static_cast<size_t>(system.Size())), yp(y.size());
  system.InitialState(0.0, y, yp);
  IdaSolver solver(IdaLinearSolverKind::kKlu, options);
  TurnRun run;
  run.summary = solver.Solve(system, 0.0, y, yp, std::vector<double>{t_end},
                             [&](double t, std::span<const double> yy, std::span<const double>) {
                               if (t > 0.0) run.end.assign(yy.begin(), yy.end());
                               return true;
                             });
  EXPECT_TRUE(run.summary.Succeeded()) << run.summary.message;
  return run;
}

// The driven whirl rod at half its first whirling speed (0.5 x 127.6 rad/s) as in
// bench/whirl_driven_rms.py, 50 elements, 0.1 s: about 6.4 rad of spin.
TEST(JacobianTurnBoundTest, RemovesTheNewtonFailuresOfASpinningRodAndKeepsItsOrbit) {
  const ShotModel model(Case("whirl_rod_driven.toml", {{"part.rod.elements", "50"},
                                                       {"spin_drive.0.spin_rate", "63.78"},
                                                       {"initial.spin_rate", "63.78"}}));
  ASSERT_TRUE(model.HasAlgebraic());
  SolverOptions options = WithRtol(SolverOptions{}, 1e-5);
  const TurnRun plain = Solve(model, options, 0.1);
  options.jacobian_max_turn_rad = 0.05;
  const TurnRun bounded = Solve(model, options, 0.1);
  // Without the bound IDA's held matrix fails Newton again and again (measured 23 here, one
  // per ≈ 0.28 rad); with it none fail (measured 0). A few at the start would still be the
  // bound's job done: allow 2. 10 is well below the 23 a plain run has.
  EXPECT_GT(plain.summary.convergence_failures, 10);
  EXPECT_LE(bounded.summary.convergence_failures, 2);
  // More model Jacobians is the price: about one per 0.05 rad, 6.4 / 0.05 ≈ 128 (measured 130
  // against 54).
  EXPECT_GT(bounded.summary.jacobian_evaluations, plain.summary.jacobian_evaluations);
  // Same orbit: the mid-span node's transverse position. Both runs are at rtol 1e-5, where the
  // orbit error is ~1 % of its ≈ 1.3 mm radius (docs/solvers.md, "Driven whirl rod"), so
  // 5e-5 m (≈ 4 % of the radius) allows both errors (measured difference 5.5e-6 m) and still
  // fails a Newton that accepted wrong corrections.
  ASSERT_EQ(plain.end.size(), bounded.end.size());
  for (const char* name : {"rod.node[25].py", "rod.node[25].pz"}) {
    const size_t i = ComponentIndex(model, name);
    EXPECT_NEAR(bounded.end[i], plain.end[i], 5e-5) << name;
  }
}

// The fired round turns by far less than 0.05 rad between IDA's own matrix updates: the bound
// never fires, and the run is the same to the last bit (the Newton solver is SUNDIALS' own).
TEST(JacobianTurnBoundTest, LeavesARunThatDoesNotTurnUntouched) {
  const ShotModel model(Case("apfsds_120mm.toml", {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}}));
  SolverOptions options;  // the case's solver table is not needed: the defaults
  const TurnRun plain = Solve(model, options, 1e-3);
  options.jacobian_max_turn_rad = 0.05;
  const TurnRun bounded = Solve(model, options, 1e-3);
  EXPECT_EQ(bounded.summary.steps, plain.summary.steps);
  EXPECT_EQ(bounded.summary.jacobian_evaluations, plain.summary.jacobian_evaluations);
  EXPECT_EQ(bounded.end, plain.end);
}

}  // namespace
}  // namespace shotdyn
