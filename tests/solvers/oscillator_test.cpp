// Linear oscillators against their closed form, for every IDA variant:
// accuracy at tight tolerance, tolerance proportionality, and the options that
// shape the step sequence (max order, max step).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct OscillatorCase {
  std::string solver;
  double zeta;
};

void PrintTo(const OscillatorCase& c, std::ostream* os) { *os << c.solver << ", zeta " << c.zeta; }

std::string CaseName(const ::testing::TestParamInfo<OscillatorCase>& param_info) {
  return Identifier(param_info.param.solver) + (param_info.param.zeta == 0.0 ? "_undamped" : "_damped");
}

// Three oscillators of different frequency (up to 16 periods in 10 s), amplitudes O(1).
OscillatorBank MakeBank(double zeta) { return OscillatorBank({kTwoPi, 3.0, 10.0}, zeta, {1.0, 0.5, -0.2}, {0.0, 1.0, 0.3}); }

SolverOptions TolerancesOf(double rtol) {
  SolverOptions options;
  options.rtol = rtol;
  // Absolute tolerances well below rtol × amplitude so rtol governs the error.
  options.atol_position_m = 1e-2 * rtol;
  options.atol_velocity_m_s = 1e-2 * rtol;
  // This smooth, non-stiff problem is where high BDF orders pay off; the project
  // default (2, chosen for undamped beam modes) would need far more steps.
  options.max_order = 5;
  return options;
}

/// Largest |x − x_exact|, |v − v_exact| over the recorded outputs.
double MaxError(const OscillatorBank& bank, const Trajectory& trajectory) {
  double error = 0.0;
  const auto m = static_cast<size_t>(bank.M());
  for (size_t k = 0; k < trajectory.t.size(); ++k) {
    for (size_t i = 0; i < m; ++i) {
      const auto exact = bank.Exact(static_cast<int>(i), trajectory.t[k]);
      error = std::max({error, std::abs(trajectory.y[k][i] - exact[0]), std::abs(trajectory.y[k][m + i] - exact[1])});
    }
  }
  return error;
}

double ErrorAt(const OscillatorCase& c, double rtol) {
  const OscillatorBank bank = MakeBank(c.zeta);
  auto solver = CreateSolver(c.solver, TolerancesOf(rtol));
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 10.0, 200);
  const SolverSummary summary = Integrate(*solver, bank, times, trajectory);
  EXPECT_TRUE(summary.Succeeded()) << summary.message;
  return MaxError(bank, trajectory);
}

class OscillatorTest : public ::testing::TestWithParam<OscillatorCase> {};

TEST_P(OscillatorTest, TestSystemJacobianMatchesDifferences) {
  // Guards the test itself: a wrong analytic Jacobian would only slow Newton down, not
  // change the answer, so it would go unnoticed. Central differences with h = 1e-6 on a
  // linear residual are exact up to rounding, ~1e-16/1e-6 = 1e-10 relative; allow 1e-7.
  const OscillatorBank bank = MakeBank(GetParam().zeta);
  EXPECT_TRUE(JacobianMatchesDifferences(bank, 0.3, {0.1, 0.2, 0.3, -0.4, 0.5, 0.6},
                                         {1.0, -2.0, 0.5, 0.1, 0.2, -0.3}, 37.5, 1e-7));
}

TEST_P(OscillatorTest, MatchesClosedFormAtTightTolerance) {
  const OscillatorBank bank = MakeBank(GetParam().zeta);
  auto solver = CreateSolver(GetParam().solver, TolerancesOf(1e-10));
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 10.0, 200);
  std::vector<double> y0(6), yp0(6);
  bank.InitialState(0.0, y0, yp0);
  const SolverSummary summary = solver->Solve(bank, 0.0, y0, yp0, times, trajectory.Observer());
  ASSERT_TRUE(summary.Succeeded()) << summary.message;

  // The observer sees t0 with the initial state untouched (no algebraic components,
  // so no IC computation), then exactly the requested times.
  ASSERT_EQ(trajectory.t.size(), times.size() + 1);
  EXPECT_EQ(trajectory.t.front(), 0.0);
  EXPECT_EQ(trajectory.y.front(), y0);
  for (size_t k = 0; k < times.size(); ++k) EXPECT_DOUBLE_EQ(trajectory.t[k + 1], times[k]);
  EXPECT_DOUBLE_EQ(summary.t_reached_s, 10.0);

  // IDA keeps each step's local error near rtol·|y| (amplitudes ≤ 10 here, velocity of the
  // ω = 10 oscillator); without damping nothing decays, so over the ~5000 steps of this run
  // the global error may add up to ~N·rtol·|y| ≈ 5000 · 1e-10 · 10 = 5e-6. That is still
  // 5e-7 of the largest amplitude: a wrong frequency, damping sign or a corrupted sparse
  // pattern fails it by orders of magnitude.
  EXPECT_LT(MaxError(bank, trajectory), 5e-6);
}

TEST_P(OscillatorTest, ErrorFallsAsToleranceIsTightened) {
  const double loose = ErrorAt(GetParam(), 1e-5);
  const double tight = ErrorAt(GetParam(), 1e-8);
  // With the local error per step held at tol, an order-p method takes steps h ∝ tol^{1/(p+1)}
  // and its global error scales as tol^{p/(p+1)}. For a 1000× tighter tolerance that is a
  // factor of at least 1000^{1/2} ≈ 31.6 even at order 1 (and 1000^{5/6} ≈ 316 at order 5):
  // require 30. An integrator ignoring rtol would give a factor of ~1.
  EXPECT_GT(loose / tight, 30.0) << "error at rtol 1e-5: " << loose << ", at 1e-8: " << tight;
  // Sanity of the loose run: not so loose that the comparison is meaningless (< 1 % of amplitude).
  EXPECT_LT(loose, 1e-2);
}

TEST_P(OscillatorTest, MaxOrderOneIsRespectedAndCostsMoreSteps) {
  const OscillatorBank bank = MakeBank(GetParam().zeta);
  const auto times = OutputTimes(0.0, 2.0, 10);
  SolverOptions options = TolerancesOf(1e-6);
  Trajectory order5_run;
  const SolverSummary order5 = Integrate(*CreateSolver(GetParam().solver, options), bank, times, order5_run);
  options.max_order = 1;
  Trajectory order1_run;
  const SolverSummary order1 = Integrate(*CreateSolver(GetParam().solver, options), bank, times, order1_run);
  ASSERT_TRUE(order5.Succeeded()) << order5.message;
  ASSERT_TRUE(order1.Succeeded()) << order1.message;
  EXPECT_EQ(order1.order_last, 1);
  EXPECT_GT(order5.order_last, 1);
  // Backward Euler needs h ∝ tol^{1/2} against ≈ tol^{1/6} at order 5: several times the steps.
  EXPECT_GT(order1.steps, 3 * order5.steps);
}

TEST_P(OscillatorTest, MaxStepBoundsTheStepSize) {
  const OscillatorBank bank = MakeBank(GetParam().zeta);
  SolverOptions options = TolerancesOf(1e-4);
  options.max_step_s = 1e-2;
  Trajectory trajectory;
  const std::vector<double> times = {1.0};
  const SolverSummary summary = Integrate(*CreateSolver(GetParam().solver, options), bank, times, trajectory);
  ASSERT_TRUE(summary.Succeeded()) << summary.message;
  // 1 s in steps of at most 0.01 s takes at least 100 steps.
  EXPECT_GE(summary.steps, 100);
  EXPECT_LE(summary.step_last_s, 1e-2 * (1.0 + 1e-12));
}

INSTANTIATE_TEST_SUITE_P(Ida, OscillatorTest,
                         ::testing::Values(OscillatorCase{"ida-klu", 0.0}, OscillatorCase{"ida-klu", 0.1},
                                           OscillatorCase{"ida-dense", 0.0}, OscillatorCase{"ida-dense", 0.1}),
                         CaseName);

}  // namespace
}  // namespace shotdyn::test
