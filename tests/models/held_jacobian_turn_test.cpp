// The turn of IDA's held Newton matrix since its model evaluation (solvers/ida/held_jacobian_turn.h),
// which both the cj shift (CjShiftedJacobian::kMaxTurn_rad) and IDA's Newton
// (SolverOptions::jacobian_max_turn_rad) bound. On the fired round's state layout, so the
// angular-velocity components are the model's own; the expected turns are |ω|max × elapsed
// time worked by hand from the values set here.

#include "solvers/ida/held_jacobian_turn.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

ShotModel FiredRound() {
  return ShotModel(ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/apfsds_120mm.toml", SolverNames(),
                                {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}}));
}

/// A state of `model` that is zero but for `rate` in its `which`-th angular-velocity component
/// and 1e3 in every other component (positions, velocities, quaternions): those must not count.
std::vector<double> StateWithRate(const ShotModel& model, int which, double rate) {
  std::vector<double> y(static_cast<size_t>(model.Size()), 1e3);
  int seen = 0;
  for (size_t i = 0; i < y.size(); ++i)
    if (model.Kinds()[i] == ComponentKind::kAngularVelocity) y[i] = seen++ == which ? rate : 0.0;
  EXPECT_GT(seen, which) << "the model has fewer angular-velocity components than asked for";
  return y;
}

TEST(HeldJacobianTurnTest, IsTheLargestAngularRateTimesTheTimeSinceTheHeldEvaluation) {
  const ShotModel model = FiredRound();
  HeldJacobianTurn turn(model);
  const std::vector<double> slow = StateWithRate(model, 4, -3.0);   // |ω|max = 3 rad/s, negative
  const std::vector<double> fast = StateWithRate(model, 17, 50.0);  // another node, 50 rad/s
  EXPECT_EQ(turn.LargestRate(slow), 3.0);
  EXPECT_EQ(turn.LargestRate(fast), 50.0);
  EXPECT_EQ(turn.TurnAtHeldRate(1.0), 0.0) << "nothing held: nothing has turned";

  turn.Hold(2e-3, slow);
  // Exact to rounding of one product and one difference: 1e-15 relative.
  EXPECT_NEAR(turn.TurnAtHeldRate(2e-3 + 4e-3), 3.0 * 4e-3, 1e-15 * 1.2e-2);
  EXPECT_NEAR(turn.TurnAtHeldRate(2e-3 - 1e-3), 3.0 * 1e-3, 1e-15 * 3e-3) << "a time before t_J turns as far";
  EXPECT_NEAR(turn.TurnAtRateOf(2e-3 + 4e-3, fast), 50.0 * 4e-3, 1e-15 * 0.2) << "at the rate of the state given";
  EXPECT_EQ(turn.TurnAtHeldRate(2e-3), 0.0);

  turn.Hold(5e-3, fast);  // a new evaluation replaces both the time and the rate
  EXPECT_NEAR(turn.TurnAtHeldRate(6e-3), 50.0 * 1e-3, 1e-15 * 5e-2);
  EXPECT_NEAR(turn.TurnAtRateOf(6e-3, slow), 3.0 * 1e-3, 1e-15 * 3e-3);
}

}  // namespace
}  // namespace shotdyn
