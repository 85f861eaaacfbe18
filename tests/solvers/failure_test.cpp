// Failure paths: every way a run can end early ends with the right TerminationReason,
// a message naming the cause, no crash, no exception out of a C callback and no
// SUNDIALS output on stderr.

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

using Fault = FaultyOscillator::Fault;

struct FaultCase {
  std::string solver;
  Fault fault;
  TerminationReason expected;
  std::string message_part;  // the IDA flag or our diagnostic the message must contain
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.solver << " expecting \"" << c.message_part << '"'; }

class FaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultTest, EndsWithTheRightReasonAndMessage) {
  const FaultCase& c = GetParam();
  constexpr double kTFail_s = 0.5;
  const FaultyOscillator system(c.fault, kTFail_s);
  SolverOptions options;
  options.fixed_step_s = 1e-2;  // genalpha's step (ignored by the others)
  auto solver = CreateSolver(c.solver, options);
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 10.0, 10);

  ::testing::internal::CaptureStderr();
  const SolverSummary summary = Integrate(*solver, system, times, trajectory);
  const std::string printed = ::testing::internal::GetCapturedStderr();

  EXPECT_EQ(summary.reason, c.expected) << ToString(summary.reason) << ": " << summary.message;
  EXPECT_NE(summary.message.find(c.message_part), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find("at t = "), std::string::npos) << summary.message;
  EXPECT_EQ(printed, "") << "SUNDIALS printed to stderr instead of going through the error handler";
  // The run got somewhere and stopped short of the end; statistics are still filled.
  EXPECT_GT(summary.t_reached_s, 0.0);
  EXPECT_LT(summary.t_reached_s, 10.0);
  EXPECT_GT(summary.steps, 0);
  // Residual faults trip at the first evaluation past 0.5 s, so no step can end beyond it.
  if (c.fault != Fault::kJacobianThrows && c.fault != Fault::kJacobianFatal) {
    EXPECT_LE(summary.t_reached_s, kTFail_s);
  }
  // The observer saw t0 and nothing after the failure.
  ASSERT_FALSE(trajectory.t.empty());
  EXPECT_LE(trajectory.t.back(), summary.t_reached_s);
}

std::vector<FaultCase> FaultCases() {
  std::vector<FaultCase> cases;
  for (const std::string solver : {"ida-klu", "ida-dense"}) {
    cases.push_back({solver, Fault::kFatal, TerminationReason::kResidualFailure, "IDA_RES_FAIL"});
    cases.push_back({solver, Fault::kRecoverableForever, TerminationReason::kResidualFailure, "IDA_REP_RES_ERR"});
    // NaN written with kOk: the wrapper turns it into a recoverable failure and says so.
    cases.push_back({solver, Fault::kNaN, TerminationReason::kResidualFailure, "non-finite"});
    // Exceptions are caught at the C boundary; their text reaches the message.
    cases.push_back({solver, Fault::kResidualThrows, TerminationReason::kResidualFailure, "test residual exploded"});
    cases.push_back({solver, Fault::kJacobianThrows, TerminationReason::kConvergenceFailures, "test Jacobian exploded"});
    cases.push_back({solver, Fault::kJacobianFatal, TerminationReason::kConvergenceFailures, "IDA_LSETUP_FAIL"});
  }
  // The solvers of issue 4. Their messages carry the SUNDIALS flag (CVODE, ARKODE) or our own
  // diagnostic (genalpha); the reasons follow IDA's: residual trouble is a residual failure,
  // Jacobian trouble a convergence failure.
  for (const std::string solver : {"cvode-klu", "arkode-dopri5", "genalpha"}) {
    cases.push_back({solver, Fault::kFatal, TerminationReason::kResidualFailure, "failed"});
    cases.push_back({solver, Fault::kRecoverableForever, TerminationReason::kResidualFailure, "at t = "});
    cases.push_back({solver, Fault::kNaN, TerminationReason::kResidualFailure, "non-finite"});
    cases.push_back({solver, Fault::kResidualThrows, TerminationReason::kResidualFailure, "test residual exploded"});
    // arkode-dopri5 is explicit: no Jacobian to fail. genalpha with a fixed step on this linear
    // system factors once at t0 and reuses it to the end (checked in the conformance suite),
    // so a Jacobian fault after t0 is never reached.
    if (solver != "cvode-klu") continue;
    cases.push_back({solver, Fault::kJacobianThrows, TerminationReason::kConvergenceFailures, "test Jacobian exploded"});
    cases.push_back({solver, Fault::kJacobianFatal, TerminationReason::kConvergenceFailures, "at t = "});
  }
  return cases;
}

std::string FaultCaseName(const ::testing::TestParamInfo<FaultCase>& param_info) {
  static const char* const kFaultNames[] = {"Fatal",          "RecoverableForever", "NaN",
                                            "ResidualThrows", "JacobianThrows",     "JacobianFatal"};
  return Identifier(param_info.param.solver) + "_" + kFaultNames[static_cast<int>(param_info.param.fault)];
}

INSTANTIATE_TEST_SUITE_P(Ida, FaultTest, ::testing::ValuesIn(FaultCases()), FaultCaseName);

class BudgetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BudgetTest, ExhaustingMaxStepsInOneIntervalIsTooMuchWork) {
  const OscillatorBank bank({6.283185307179586}, 0.0, {1.0}, {0.0});
  SolverOptions options;
  options.max_steps = 10;  // 10 s of a 1 Hz oscillator needs hundreds of steps at rtol 1e-6
  Trajectory trajectory;
  const std::vector<double> times = {10.0};
  const SolverSummary summary = Integrate(*CreateSolver(GetParam(), options), bank, times, trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kTooMuchWork) << summary.message;
  EXPECT_NE(summary.message.find("IDA_TOO_MUCH_WORK"), std::string::npos) << summary.message;
  EXPECT_LE(summary.steps, 10);
  EXPECT_LT(summary.t_reached_s, 10.0);
}

TEST_P(BudgetTest, MaxStepsIsATotalOverAllOutputIntervals) {
  const OscillatorBank bank({6.283185307179586}, 0.0, {1.0}, {0.0});
  SolverOptions options;
  options.max_steps = 50;
  options.max_order = 5;  // the step counts below were sized for the full BDF order
  // 100 intervals of 0.1 s: each needs well under 50 steps, the whole run several hundred.
  // A per-interval limit would let this succeed.
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 10.0, 100);
  const SolverSummary summary = Integrate(*CreateSolver(GetParam(), options), bank, times, trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kTooMuchWork) << summary.message;
  EXPECT_LE(summary.steps, 50);
  EXPECT_GT(summary.t_reached_s, 0.0);
  EXPECT_LT(summary.t_reached_s, 10.0);
  // Intervals completed before the budget ran out were reported.
  EXPECT_GT(trajectory.t.size(), 1u);
}

TEST_P(BudgetTest, ObserverCanStopTheRun) {
  const OscillatorBank bank({6.283185307179586}, 0.0, {1.0}, {0.0});
  const auto times = OutputTimes(0.0, 1.0, 10);
  int calls = 0;
  const OutputObserver stop_at_third = [&calls](double, std::span<const double>, std::span<const double>) {
    return ++calls < 3;
  };
  std::vector<double> y0(2), yp0(2);
  bank.InitialState(0.0, y0, yp0);
  const SolverSummary summary = CreateSolver(GetParam(), SolverOptions{})->Solve(bank, 0.0, y0, yp0, times, stop_at_third);
  EXPECT_EQ(summary.reason, TerminationReason::kStoppedByObserver) << summary.message;
  EXPECT_EQ(calls, 3);  // t0, times[0], times[1]
  EXPECT_DOUBLE_EQ(summary.t_reached_s, times[1]);
  EXPECT_GT(summary.steps, 0);

  // Stopping at t0 takes no step at all.
  calls = 0;
  const OutputObserver stop_at_once = [&calls](double, std::span<const double>, std::span<const double>) {
    ++calls;
    return false;
  };
  const SolverSummary at_t0 = CreateSolver(GetParam(), SolverOptions{})->Solve(bank, 0.0, y0, yp0, times, stop_at_once);
  EXPECT_EQ(at_t0.reason, TerminationReason::kStoppedByObserver);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(at_t0.steps, 0);
  EXPECT_EQ(at_t0.t_reached_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ida, BudgetTest, ::testing::Values("ida-klu", "ida-dense"), SolverParamName);

}  // namespace
}  // namespace shotdyn::test
