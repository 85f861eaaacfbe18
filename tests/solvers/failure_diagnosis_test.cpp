// Failure diagnosis in model terms: the failure message names the component
// (DaeSystem::ComponentName) whose residual row went non-finite, and after a spent
// step budget the component that limits the step size.

#include <gtest/gtest.h>

#include <string>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

class FailureDiagnosis : public ::testing::TestWithParam<std::string> {};

TEST_P(FailureDiagnosis, NonFiniteResidualNamesItsRow) {
  // FaultyOscillator writes NaN into r[0] past t = 0.5 s; ComponentName(0) = "y[0]".
  const FaultyOscillator system(FaultyOscillator::Fault::kNaN, 0.5);
  auto solver = CreateSolver(GetParam(), SolverOptions{});
  Trajectory trajectory;
  const SolverSummary summary = Integrate(*solver, system, OutputTimes(0.0, 10.0, 10), trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kResidualFailure) << summary.message;
  EXPECT_NE(summary.message.find("residual produced a non-finite value at t = "), std::string::npos)
      << summary.message;
  EXPECT_NE(summary.message.find("(entry 0: row of " + system.ComponentName(0) + ")"), std::string::npos)
      << summary.message;
}

TEST_P(FailureDiagnosis, SpentStepBudgetNamesTheComponentLimitingTheStep) {
  // Three undamped oscillators of equal amplitude; the error of BDF2 grows as ω³ (positions)
  // and ω⁴ (velocities), so the fast one, ω = 20 rad/s (x_2 = y[2], v_2 = y[5]), limits the
  // step size by a factor of 10³ or more over the others once past the start-up steps.
  const OscillatorBank system({1.0, 2.0, 20.0}, 0.0, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
  SolverOptions options;
  options.max_steps = 300;  // BDF2 at rtol 1e-6: about 0.09 s, over a quarter period of the fast one
  auto solver = CreateSolver(GetParam(), options);
  Trajectory trajectory;
  const SolverSummary summary = Integrate(*solver, system, OutputTimes(0.0, 10.0, 10), trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kTooMuchWork) << summary.message;
  EXPECT_GT(summary.t_reached_s, 0.05);  // past the start-up steps, where the step size is still growing
  const bool names_fast_oscillator =
      summary.message.find("likely cause: the step size is limited most by y[2] ") != std::string::npos ||
      summary.message.find("likely cause: the step size is limited most by y[5] ") != std::string::npos;
  EXPECT_TRUE(names_fast_oscillator) << summary.message;
}

INSTANTIATE_TEST_SUITE_P(Ida, FailureDiagnosis, ::testing::Values("ida-klu", "ida-dense"), SolverParamName);

}  // namespace
}  // namespace shotdyn::test
