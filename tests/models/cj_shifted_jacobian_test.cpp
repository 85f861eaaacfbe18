// IDA's held Newton matrix shifted to a new cj (solvers/ida/cj_shifted_jacobian.h) against the
// model's own Jacobian at that cj, on the fired round. The shift rests on F being linear in y'
// with ∂F/∂y' = the constant diagonal RateDiagonal reports; a rate term off the diagonal, or
// one that depends on the state, makes the shifted matrix differ from the evaluated one.

#include "solvers/ida/cj_shifted_jacobian.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

struct Fixture {
  ShotModel model;
  std::vector<double> y, yp;
  explicit Fixture(const CaseSpec& spec) : model(spec) {
    y.resize(static_cast<size_t>(model.Size()));
    yp.resize(y.size());
    model.InitialState(0.0, y, yp);
    // Away from the reference state, so bending, contact and gyroscopic terms are all active.
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (size_t i = 0; i < y.size(); ++i) {
      const auto kind = model.Kinds()[i];
      const double scale = kind == ComponentKind::kPosition ? 1e-4 : kind == ComponentKind::kOrientation ? 1e-3 : 1.0;
      y[i] += scale * n(rng);
      yp[i] += scale * n(rng);
    }
  }
  std::vector<double> Jacobian(double cj) const {
    std::vector<double> values(static_cast<size_t>(model.JacobianPattern().NonZeros()));
    EXPECT_EQ(model.Jacobian(1e-3, y, yp, cj, values), EvalStatus::kOk);
    return values;
  }
};

CaseSpec FiredRound() {
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/apfsds_120mm.toml", SolverNames(),
                      {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}});
}

TEST(CjShiftedJacobianTest, ShiftedMatrixEqualsTheModelsJacobianAtTheNewCj) {
  const Fixture f(FiredRound());
  CjShiftedJacobian shifted(f.model, f.model.JacobianPattern(), 2);
  ASSERT_TRUE(shifted.Enabled());
  const double cj0 = 3.0e5;  // 2/h at h ≈ 7 µs; then a step twice as long and one 40 % shorter
  const std::vector<double> held = f.Jacobian(cj0);
  shifted.Hold(10, cj0, held);
  for (const auto& [steps, cj] : {std::pair{11L, 1.5e5}, std::pair{12L, 4.2e5}}) {
    std::vector<double> got(held.size(), -1.0);
    ASSERT_TRUE(shifted.TryShift(steps, 0.0, cj, got));
    const std::vector<double> want = f.Jacobian(cj);
    // Entry by entry, as the rotational rows (I cj ~ 1e-2) sit 1e11 below the axial stiffness:
    // the shift is one addition to the held entry, so rounding of the held and evaluated
    // entries (a few ulps of each) is all that may differ; a wrong D_ii or a rate term the
    // diagonal misses shows at (cj − cj0) D_ii ≫ that.
    for (size_t k = 0; k < want.size(); ++k)
      ASSERT_LE(std::abs(got[k] - want[k]), 1e-14 * (std::abs(held[k]) + std::abs(want[k])) + 1e-300)
          << "entry " << k << ": shifted " << got[k] << ", evaluated " << want[k];
  }
  EXPECT_EQ(shifted.Shifts(), 2);
}

TEST(CjShiftedJacobianTest, EvaluatesAfreshWhenAskedTwiceAtOneStepAfterTheShiftLimitOrTurnedTooFar) {
  const Fixture f(FiredRound());
  CjShiftedJacobian shifted(f.model, f.model.JacobianPattern(), 2);
  std::vector<double> values = f.Jacobian(1e5);
  // The turn since the held evaluation (HeldJacobianTurn, tested on its own) against the bound.
  const double bound_rad = CjShiftedJacobian::kMaxTurn_rad;
  EXPECT_FALSE(shifted.TryShift(0, 0.0, 1e5, values)) << "nothing held yet";
  shifted.Hold(0, 1e5, values);
  EXPECT_FALSE(shifted.TryShift(0, 0.0, 2e5, values)) << "asked again with no step accepted: the held matrix may have failed";
  shifted.Hold(0, 2e5, values);
  EXPECT_TRUE(shifted.TryShift(5, 0.5 * bound_rad, 1e5, values));
  EXPECT_TRUE(shifted.TryShift(9, bound_rad, 2e5, values)) << "at the bound is still within it";
  EXPECT_FALSE(shifted.TryShift(14, 0.0, 1e5, values)) << "two shifts in a row is the limit";
  shifted.Hold(14, 2e5, values);
  EXPECT_FALSE(shifted.TryShift(15, 1.1 * bound_rad, 1e5, values)) << "turned past the bound since the held evaluation";
  EXPECT_TRUE(shifted.TryShift(16, 0.9 * bound_rad, 1e5, values)) << "a refusal is no shift: the count in a row holds";
  EXPECT_EQ(shifted.Shifts(), 3);
}

TEST(CjShiftedJacobianTest, DisabledWithoutARateDiagonalOrWithZeroShifts) {
  const Fixture f(FiredRound());
  EXPECT_FALSE(CjShiftedJacobian(f.model, f.model.JacobianPattern(), 0).Enabled());
  // A pattern without the diagonal cannot take the shift.
  PatternBuilder builder(f.model.Size());
  for (int i = 1; i < f.model.Size(); ++i) builder.Add(i - 1, i);
  EXPECT_FALSE(CjShiftedJacobian(f.model, builder.Build(), 2).Enabled());
}

}  // namespace
}  // namespace shotdyn
