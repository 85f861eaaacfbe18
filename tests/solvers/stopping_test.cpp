// Stopping on request: SolverOptions::interrupt and max_wall_time_s end a run with
// kInterrupted / kWallClockLimit at the last completed step, after the observer has
// seen every output up to there and none beyond; with neither triggered a run is
// bit-identical to one without them.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

/// An oscillator whose residual takes at least 200 µs, so a run has a known minimum duration.
class SlowOscillator : public OscillatorBank {
 public:
  SlowOscillator() : OscillatorBank({2.0 * std::numbers::pi}, 0.0, {1.0}, {0.0}) {}

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    return OscillatorBank::DoResidual(t, y, yp, r);
  }
};

class Stopping : public ::testing::TestWithParam<std::string> {};

TEST_P(Stopping, InterruptFlagStopsAtTheNextStepAfterItIsSet) {
  const GglPendulum system(1.0, 1.0, 9.81, 0.3);  // with multipliers, so IDACalcIC runs too
  std::atomic<bool> interrupt{false};
  SolverOptions options;
  options.interrupt = &interrupt;
  auto solver = CreateSolver(GetParam(), options);
  const auto times = OutputTimes(0.0, 2.0, 20);
  Trajectory trajectory;
  OutputObserver record = trajectory.Observer();
  std::vector<double> y0(6), yp0(6);
  system.InitialState(0.0, y0, yp0);
  // The "signal" arrives while the third output is being recorded.
  const SolverSummary summary = solver->Solve(system, 0.0, y0, yp0, times,
                                              [&](double t, std::span<const double> y, std::span<const double> yp) {
                                                if (trajectory.t.size() == 3) interrupt = true;
                                                return record(t, y, yp);
                                              });
  EXPECT_EQ(summary.reason, TerminationReason::kInterrupted) << summary.message;
  EXPECT_NE(summary.message.find("interrupted at t = "), std::string::npos) << summary.message;
  EXPECT_EQ(summary.message.find("residual"), std::string::npos) << "a stop is not a residual failure: " << summary.message;
  ASSERT_EQ(trajectory.t.size(), 4u);  // t0 and outputs 1..3, nothing after the flag
  EXPECT_GE(summary.t_reached_s, times[2]);
  EXPECT_LT(summary.t_reached_s, times[3]);
}

TEST_P(Stopping, InterruptFlaggedBeforeTheRunStopsAtTheStart) {
  const GglPendulum system(1.0, 1.0, 9.81, 0.3);
  const std::atomic<bool> interrupt{true};
  SolverOptions options;
  options.interrupt = &interrupt;
  auto solver = CreateSolver(GetParam(), options);
  Trajectory trajectory;
  const SolverSummary summary = Integrate(*solver, system, OutputTimes(0.0, 1.0, 10), trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kInterrupted) << summary.message;
  EXPECT_EQ(summary.t_reached_s, 0.0);
  EXPECT_TRUE(trajectory.t.empty());  // stopped inside IDACalcIC, before the first observation
}

TEST_P(Stopping, WallClockLimitStopsALongRunNearTheLimit) {
  const SlowOscillator system;
  SolverOptions options;
  options.max_wall_time_s = 0.1;
  options.max_step_s = 1e-3;  // ≥ 1e4 steps over 10 s, each ≥ 200 µs: ≥ 2 s without the limit
  auto solver = CreateSolver(GetParam(), options);
  Trajectory trajectory;
  const SolverSummary summary = Integrate(*solver, system, OutputTimes(0.0, 10.0, 100), trajectory);
  EXPECT_EQ(summary.reason, TerminationReason::kWallClockLimit) << summary.message;
  EXPECT_NE(summary.message.find("wall-clock limit of 0.1 s was reached at t = "), std::string::npos)
      << summary.message;
  EXPECT_GT(summary.t_reached_s, 0.0);
  EXPECT_LT(summary.t_reached_s, 10.0);
  EXPECT_GE(summary.wall_time_s, 0.1);
  // Polled at every residual (≈ 200 µs apart): the overshoot is one residual plus the
  // bookkeeping after it; 0.4 s leaves room for a loaded 2-core CI machine.
  EXPECT_LT(summary.wall_time_s, 0.5);
  ASSERT_FALSE(trajectory.t.empty());
  EXPECT_LE(trajectory.t.back(), summary.t_reached_s);
}

TEST_P(Stopping, UntriggeredLimitsLeaveTheResultsBitIdentical) {
  const GglPendulum system(1.0, 1.0, 9.81, 0.3);
  const auto times = OutputTimes(0.0, 2.0, 20);
  Trajectory plain, guarded;
  auto plain_solver = CreateSolver(GetParam(), SolverOptions{});
  const SolverSummary a = Integrate(*plain_solver, system, times, plain);
  const std::atomic<bool> interrupt{false};
  SolverOptions options;
  options.interrupt = &interrupt;
  options.max_wall_time_s = 3600.0;
  auto guarded_solver = CreateSolver(GetParam(), options);
  const SolverSummary b = Integrate(*guarded_solver, system, times, guarded);
  ASSERT_TRUE(a.Succeeded() && b.Succeeded()) << a.message << " / " << b.message;
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.residual_evaluations, b.residual_evaluations);
  EXPECT_EQ(plain.t, guarded.t);
  EXPECT_EQ(plain.y, guarded.y);  // exact: the checks never touch the numbers
  EXPECT_EQ(plain.yp, guarded.yp);
}

TEST(StoppingOptions, NegativeWallClockLimitIsRejected) {
  SolverOptions options;
  options.max_wall_time_s = -1.0;
  EXPECT_THROW((void)CreateSolver("ida-klu", options), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Ida, Stopping, ::testing::Values("ida-klu", "ida-dense"), SolverParamName);

}  // namespace
}  // namespace shotdyn::test
