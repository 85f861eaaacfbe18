// The factory, option and input validation, and the summary every solver fills.

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

TEST(SolverFactory, NamesEverySolver) {
  EXPECT_EQ(SolverNames(),
            (std::vector<std::string>{"ida-klu", "ida-dense", "cvode-klu", "arkode-dopri5", "genalpha"}));
  for (const auto& name : SolverNames()) EXPECT_NE(CreateSolver(name, SolverOptions{}), nullptr) << name;
}

TEST(SolverFactory, UnknownNameThrowsListingTheAcceptedOnes) {
  try {
    (void)CreateSolver("ida-superlu", SolverOptions{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ida-superlu"), std::string::npos) << what;
    for (const auto& name : SolverNames()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(SolverFactory, OutOfRangeOptionsThrow) {
  const auto with = [](auto change) {
    SolverOptions options;
    change(options);
    return options;
  };
  for (const auto& name : SolverNames()) {
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.rtol = 0.0; })), std::invalid_argument);
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.atol_velocity_m_s = -1.0; })),
                 std::invalid_argument);
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.max_order = 6; })), std::invalid_argument);
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.max_order = 0; })), std::invalid_argument);
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.max_steps = 0; })), std::invalid_argument);
    EXPECT_THROW((void)CreateSolver(name, with([](SolverOptions& o) { o.max_step_s = -1e-3; })),
                 std::invalid_argument);
  }
}

TEST(SolverFactory, InconsistentInputsThrow) {
  const OscillatorBank bank({2.0 * std::numbers::pi}, 0.0, {1.0}, {0.0});
  auto solver = CreateSolver("ida-klu", SolverOptions{});
  const std::vector<double> y0 = {1.0, 0.0};
  const std::vector<double> yp0 = {0.0, -39.47841760435743};
  const std::vector<double> short_state = {1.0};
  const std::vector<double> good_times = {1.0};
  const std::vector<double> not_increasing = {0.5, 0.5};
  const std::vector<double> before_t0 = {-1.0};
  const std::vector<double> none;
  Trajectory trajectory;
  EXPECT_THROW((void)solver->Solve(bank, 0.0, short_state, yp0, good_times, trajectory.Observer()),
               std::invalid_argument);
  EXPECT_THROW((void)solver->Solve(bank, 0.0, y0, yp0, not_increasing, trajectory.Observer()), std::invalid_argument);
  EXPECT_THROW((void)solver->Solve(bank, 0.0, y0, yp0, before_t0, trajectory.Observer()), std::invalid_argument);
  EXPECT_THROW((void)solver->Solve(bank, 0.0, y0, yp0, none, trajectory.Observer()), std::invalid_argument);
  EXPECT_TRUE(trajectory.t.empty());  // rejected before any work
}

class SummaryTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SummaryTest, EveryFieldIsFilled) {
  const OscillatorBank bank({2.0 * std::numbers::pi, 3.0}, 0.05, {1.0, 0.0}, {0.0, 1.0});
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 5.0, 20);
  const SolverSummary s = Integrate(*CreateSolver(GetParam(), SolverOptions{}), bank, times, trajectory);
  ASSERT_TRUE(s.Succeeded()) << s.message;
  EXPECT_EQ(s.solver, GetParam());
  EXPECT_FALSE(s.message.empty());
  EXPECT_DOUBLE_EQ(s.t_reached_s, 5.0);
  EXPECT_GT(s.steps, 0);
  // Every step needs at least one Newton iteration, each of which evaluates the residual.
  EXPECT_GE(s.newton_iterations, s.steps);
  EXPECT_GE(s.residual_evaluations, s.newton_iterations);
  // Exact Jacobian, reused across steps (5 s of oscillation needs several re-evaluations as cj
  // changes, far fewer than steps) — this also exercises the KLU pattern being rewritten.
  // The bank's ∂F/∂y' is the constant diagonal I, so IDA shifts a held matrix to a new cj
  // (solvers/ida/cj_shifted_jacobian.h) for some factorisations instead of evaluating the model.
  EXPECT_GT(s.jacobian_evaluations, 1);
  EXPECT_LT(s.jacobian_evaluations, s.linear_setups);
  EXPECT_LT(s.jacobian_evaluations, s.steps);
  EXPECT_GE(s.error_test_failures, 0);
  EXPECT_GE(s.convergence_failures, 0);
  EXPECT_GE(s.order_last, 1);
  EXPECT_LE(s.order_last, 5);
  EXPECT_GT(s.step_last_s, 0.0);
  EXPECT_GE(s.wall_time_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ida, SummaryTest, ::testing::Values("ida-klu", "ida-dense"), SolverParamName);

}  // namespace
}  // namespace shotdyn::test
