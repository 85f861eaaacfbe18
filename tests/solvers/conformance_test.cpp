// The one conformance suite every solver of SolverNames() passes: a linear oscillator
// against its closed form, the order of convergence, a constrained pendulum (taken by the
// DAE solvers, refused cleanly by the ODE-form ones), the common SolverSummary, and the
// step budget, wall-clock limit and interrupt. Kept to a few seconds in all.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Solvers that integrate F(t, y, y') = 0 with algebraic components; the others take only
// the ODE form y' = −F(t, y, 0)/D and must refuse constrained systems.
const std::set<std::string> kDaeSolvers = {"ida-klu", "ida-dense", "genalpha"};
// Fixed-step solvers: their accuracy is set by the step, not by rtol.
const std::set<std::string> kFixedStepSolvers = {"genalpha"};

bool IsDae(const std::string& solver) { return kDaeSolvers.count(solver) > 0; }
bool IsFixedStep(const std::string& solver) { return kFixedStepSolvers.count(solver) > 0; }

/// Tolerances with atol well below rtol × amplitude so rtol governs; BDF up to order 5 on
/// these smooth, non-stiff problems; `step_s` for the fixed-step solvers.
SolverOptions Options(double rtol, double step_s) {
  SolverOptions options;
  options.rtol = rtol;
  options.atol_position_m = 1e-2 * rtol;
  options.atol_velocity_m_s = 1e-2 * rtol;
  options.max_order = 5;
  options.fixed_step_s = step_s;
  return options;
}

// Three oscillators, ω up to 10 rad/s, amplitudes O(1), light damping.
OscillatorBank MakeBank() { return OscillatorBank({kTwoPi, 3.0, 10.0}, 0.05, {1.0, 0.5, -0.2}, {0.0, 1.0, 0.3}); }

double MaxError(const OscillatorBank& bank, const Trajectory& trajectory) {
  double error = 0.0;
  const auto m = static_cast<size_t>(bank.M());
  for (size_t k = 0; k < trajectory.t.size(); ++k)
    for (size_t i = 0; i < m; ++i) {
      const auto exact = bank.Exact(static_cast<int>(i), trajectory.t[k]);
      error = std::max({error, std::abs(trajectory.y[k][i] - exact[0]), std::abs(trajectory.y[k][m + i] - exact[1])});
    }
  return error;
}

double OscillatorError(const std::string& solver, const SolverOptions& options, double t_end_s) {
  const OscillatorBank bank = MakeBank();
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, t_end_s, 20);
  const SolverSummary summary = Integrate(*CreateSolver(solver, options), bank, times, trajectory);
  EXPECT_TRUE(summary.Succeeded()) << summary.message;
  EXPECT_EQ(trajectory.t.size(), times.size() + 1);
  return MaxError(bank, trajectory);
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, TakesAnOdeSystem) {
  const OscillatorBank bank = MakeBank();
  EXPECT_EQ(CreateSolver(GetParam(), Options(1e-6, 1e-3))->Refusal(bank), "");
}

TEST_P(Conformance, OscillatorMatchesClosedForm) {
  const std::string& solver = GetParam();
  // Adaptive: rtol 1e-9 over 2 s; the global error is bounded by ~N·rtol·|y| over the N ≲ 2000
  // steps, ≤ 2000 · 1e-9 · 3 ≈ 6e-6 (|v| ≤ 3 here). Fixed step h = 1e-4: a second-order method's
  // phase error is ~C (hω)² ω t with C ≲ 1 (trapezoidal rule C = 1/12), ≤ 1e-6 · 10 · 2 = 2e-5
  // rad on the ω = 10 oscillator, times its velocity amplitude ≈ 2: 4e-5 (its outputs, linearly
  // interpolated between steps, add ≤ h²|y''|/8 ≈ 3e-8). Both are far below the
  // O(1) error of a wrong frequency, damping or Jacobian pattern.
  const double error = OscillatorError(solver, Options(1e-9, 1e-4), 2.0);
  EXPECT_LT(error, IsFixedStep(solver) ? 4e-5 : 6e-6) << solver;
}

TEST_P(Conformance, ErrorShrinksAtTheMethodsOrder) {
  const std::string& solver = GetParam();
  if (IsFixedStep(solver)) {
    // Second order: halving h divides the global error by 4. At hω ≤ 0.04 (h = 4e-3, ω = 10)
    // the next term is O((hω)²) ≈ 2e-3 relative, and the Newton error (rtol 1e-12) is far below
    // the discretisation error (≥ 1e-6): the ratio must be 4 within ±0.3.
    for (double rho : {0.8, 0.0, 1.0}) {
      SolverOptions coarse = Options(1e-12, 4e-3);
      coarse.rho_infinity = rho;
      SolverOptions fine = coarse;
      fine.fixed_step_s = 2e-3;
      const double ratio = OscillatorError(solver, coarse, 2.0) / OscillatorError(solver, fine, 2.0);
      EXPECT_NEAR(ratio, 4.0, 0.3) << "rho_infinity " << rho;
    }
  } else {
    // Local error per step held at tol: an order-p method takes h ∝ tol^{1/(p+1)} and its global
    // error scales as tol^{p/(p+1)}, a factor ≥ 1000^{1/2} ≈ 31.6 for 1000× tighter tolerance even
    // at p = 1: require 30. A solver ignoring rtol gives ~1.
    const double loose = OscillatorError(solver, Options(1e-5, 0.0), 2.0);
    const double tight = OscillatorError(solver, Options(1e-8, 0.0), 2.0);
    EXPECT_GT(loose / tight, 30.0) << "error at rtol 1e-5: " << loose << ", at 1e-8: " << tight;
    EXPECT_LT(loose, 1e-2);  // and the loose run is still meaningful (< 1 % of the amplitude)
  }
}

// Pendulum: L = 1.5 m, m = 2 kg, released at 2 rad (≈ 115°), so its exact period is 33 %
// longer than the small-angle one; after one exact period it is back at its initial state.
constexpr double kLength_m = 1.5;
constexpr double kMass_kg = 2.0;
constexpr double kGravity_m_s2 = 9.81;
constexpr double kTheta0_rad = 2.0;
double PendulumPeriod() {
  return 4.0 * std::sqrt(kLength_m / kGravity_m_s2) * EllipticK(std::sin(kTheta0_rad / 2.0));
}

struct PendulumRun {
  SolverSummary summary;
  double return_error_m = 0.0;    // |q(T) − q(0)| after one exact period
  double max_constraint_m2 = 0.0;  // max |x² + y² − L²| over the outputs
};

PendulumRun RunPendulum(const std::string& solver, const SolverOptions& options) {
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, PendulumPeriod(), 50);
  PendulumRun run;
  run.summary = Integrate(*CreateSolver(solver, options), pendulum, times, trajectory);
  if (trajectory.y.empty()) return run;
  const auto& first = trajectory.y.front();
  const auto& last = trajectory.y.back();
  run.return_error_m = std::hypot(last[0] - first[0], last[1] - first[1]);
  for (const auto& y : trajectory.y) run.max_constraint_m2 = std::max(run.max_constraint_m2, std::abs(pendulum.Constraint(y)));
  return run;
}

TEST_P(Conformance, ConstrainedPendulumIsTakenOrRefused) {
  const std::string& solver = GetParam();
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  const SolverOptions options = Options(1e-9, 1e-4);
  auto integrator = CreateSolver(solver, options);
  if (!IsDae(solver)) {
    const std::string why = integrator->Refusal(pendulum);
    EXPECT_NE(why.find("2 algebraic components"), std::string::npos) << why;
    EXPECT_NE(why.find("ida-klu"), std::string::npos) << why;  // names what to use instead
    Trajectory trajectory;
    EXPECT_THROW((void)Integrate(*integrator, pendulum, OutputTimes(0.0, 1.0, 2), trajectory), std::invalid_argument);
    EXPECT_TRUE(trajectory.t.empty());  // refused before any work
    return;
  }
  EXPECT_EQ(integrator->Refusal(pendulum), "");
  const PendulumRun run = RunPendulum(solver, options);
  ASSERT_TRUE(run.summary.Succeeded()) << run.summary.message;
  // Back at the start after one exact period. Adaptive at rtol 1e-9: ≲ N·rtol·L over N ≲ 3000
  // steps ≈ 5e-6 m. genalpha at h = 1e-4 s (≈ 3e4 steps per period of 3.3 s, ω ≈ 2 rad/s): the
  // phase error C (hω)² ω T ≲ 4e-8 · 2 · 3.3 ≈ 3e-7 rad, at a speed of at most √(2gL(1 − cos θ₀)) ≈ 6.4
  // m/s over ω: ≲ 1e-6 m. Allow 1e-5 m for both; a wrong multiplier sign is off by metres.
  EXPECT_LT(run.return_error_m, 1e-5);
  // The position constraint at the outputs. IDA: Newton accuracy at the steps, and its
  // interpolant satisfies g only to its own local error, ≲ 100 · rtol · L² ≈ 2e-7 m² (as in
  // pendulum_test). genalpha: g = 0 at every t_{n+α_f} to Newton accuracy, outputs linearly
  // interpolated between steps, off the circle by ≤ h²|a|/8 ≈ 1e-8 · 10 / 8 ≈ 1.3e-8 m, i.e.
  // |g| ≲ 2L · 1.3e-8 ≈ 4e-8 m². The same 2.25e-7 m² bound covers both; a drifting,
  // unstabilised constraint grows far past it within one period.
  EXPECT_LT(run.max_constraint_m2, 100.0 * 1e-9 * kLength_m * kLength_m);
}

TEST_P(Conformance, ConstrainedPendulumConvergesAtTheMethodsOrder) {
  const std::string& solver = GetParam();
  if (!IsDae(solver)) GTEST_SKIP() << solver << " refuses constrained systems (checked above)";
  if (IsFixedStep(solver)) {
    // Second order with multipliers too: at h = 1e-3 s the return error is ~3e-8 m, well above
    // the Newton error at rtol 1e-12 (~N · 0.1 · rtol · L ≈ 5e-10 m over N ≈ 3300 steps). The
    // halved step must divide it by 4 within ±0.3: higher-order terms are O(hω_eff) with the
    // pendulum's fastest time scale (λ/m ≈ 10 s⁻², ω_eff ≈ 5 rad/s): ≲ 3 % at h = 1e-3.
    const double coarse = RunPendulum(solver, Options(1e-12, 1e-3)).return_error_m;
    const double fine = RunPendulum(solver, Options(1e-12, 5e-4)).return_error_m;
    EXPECT_NEAR(coarse / fine, 4.0, 0.3) << "return error at h = 1e-3: " << coarse << ", at 5e-4: " << fine;
  } else {
    // As for the oscillator: 1000× tighter tolerance, ≥ 30× smaller error at any order ≥ 1.
    const double loose = RunPendulum(solver, Options(1e-5, 0.0)).return_error_m;
    const double tight = RunPendulum(solver, Options(1e-8, 0.0)).return_error_m;
    EXPECT_GT(loose / tight, 30.0) << "return error at rtol 1e-5: " << loose << ", at 1e-8: " << tight;
  }
}

TEST_P(Conformance, RefusesASystemWithoutRateDiagonalUnlessItIsADaeSolver) {
  // An oscillator that does not declare its ∂F/∂y' constant and diagonal.
  class NoRateDiagonal : public OscillatorBank {
   public:
    NoRateDiagonal() : OscillatorBank({kTwoPi}, 0.0, {1.0}, {0.0}) {}
    bool RateDiagonal(std::span<double> /*d*/) const override { return false; }
  };
  const NoRateDiagonal system;
  const std::string why = CreateSolver(GetParam(), Options(1e-6, 1e-3))->Refusal(system);
  if (IsDae(GetParam())) {
    EXPECT_EQ(why, "");
  } else {
    EXPECT_NE(why.find("not a constant diagonal"), std::string::npos) << why;
  }
}

TEST_P(Conformance, SummaryIsFilled) {
  const std::string& solver = GetParam();
  const OscillatorBank bank = MakeBank();
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 5.0, 20);
  const SolverSummary s = Integrate(*CreateSolver(solver, Options(1e-6, 1e-2)), bank, times, trajectory);
  ASSERT_TRUE(s.Succeeded()) << s.message;
  EXPECT_EQ(s.solver, solver);
  EXPECT_NE(s.message.find(solver), std::string::npos) << s.message;
  EXPECT_DOUBLE_EQ(s.t_reached_s, 5.0);
  EXPECT_GT(s.steps, 0);
  EXPECT_GE(s.residual_evaluations, s.steps);
  EXPECT_GE(s.error_test_failures, 0);
  EXPECT_GE(s.convergence_failures, 0);
  EXPECT_GE(s.order_last, 1);
  EXPECT_LE(s.order_last, 5);
  EXPECT_GT(s.step_last_s, 0.0);
  EXPECT_GT(s.wall_time_s, 0.0);
  if (solver == "arkode-dopri5") {
    // Explicit: no Newton, no Jacobian; Dormand–Prince has 7 stages, the first reused (FSAL).
    EXPECT_EQ(s.newton_iterations, 0);
    EXPECT_EQ(s.jacobian_evaluations, 0);
    EXPECT_EQ(s.linear_setups, 0);
    EXPECT_GE(s.residual_evaluations, 6 * s.steps);
    EXPECT_EQ(s.order_last, 5);
  } else {
    // Implicit: every step needs a Newton iteration; the exact Jacobian is factored at least
    // once and reused across steps (5 s at these steps: far fewer factorisations than steps).
    EXPECT_GE(s.newton_iterations, s.steps);
    EXPECT_GE(s.jacobian_evaluations, 1);
    EXPECT_GE(s.linear_setups, 1);
    EXPECT_LT(s.linear_setups, s.steps);
  }
  if (solver == "ida-klu" || solver == "ida-dense" || solver == "genalpha") {
    // These time their residual, Jacobian, factorisation and solve calls: each is positive
    // and, being parts of the run, together they stay below its wall time.
    EXPECT_GT(s.residual_time_s, 0.0);
    EXPECT_GT(s.jacobian_time_s, 0.0);
    EXPECT_GT(s.factorisation_time_s, 0.0);
    EXPECT_GT(s.linear_solve_time_s, 0.0);
    EXPECT_LE(s.residual_time_s + s.jacobian_time_s + s.factorisation_time_s + s.linear_solve_time_s, s.wall_time_s);
  }
  if (IsFixedStep(solver)) {
    // 5 s in steps of 1e-2 s landing on outputs every 0.25 s: exactly 500 steps.
    EXPECT_EQ(s.steps, 500);
    EXPECT_NEAR(s.step_last_s, 1e-2, 1e-12);
    EXPECT_EQ(s.order_last, 2);
    // A linear system at a fixed step: cj never changes and Newton with the exact matrix
    // converges in one correction, so the factorisation of the first step serves the whole run.
    EXPECT_EQ(s.linear_setups, 1);
    EXPECT_EQ(s.jacobian_evaluations, 1);
  }
}

// The step budget, the wall clock and the interrupt flag. IdaSolver's stopping logic is being
// extended on another branch (wall clock, interrupt): until then only the step budget is
// checked for it.
TEST_P(Conformance, StopsAtTheStepBudget) {
  SolverOptions options = Options(1e-8, 1e-3);
  options.max_steps = 25;
  const OscillatorBank bank = MakeBank();
  Trajectory trajectory;
  const SolverSummary s = Integrate(*CreateSolver(GetParam(), options), bank, OutputTimes(0.0, 5.0, 5), trajectory);
  EXPECT_EQ(s.reason, TerminationReason::kTooMuchWork) << s.message;
  EXPECT_EQ(s.steps, 25);  // no more, and the budget is counted over the whole run
  EXPECT_LT(s.t_reached_s, 5.0);
}

TEST_P(Conformance, StopsWhenInterruptedDuringTheRun) {
  std::atomic<bool> interrupt{false};
  SolverOptions options = Options(1e-8, 1e-3);
  options.interrupt = &interrupt;
  const OscillatorBank bank = MakeBank();
  const std::vector<double> times = OutputTimes(0.0, 5.0, 10);
  std::vector<double> y0(static_cast<size_t>(bank.Size())), yp0(y0.size());
  bank.InitialState(0.0, y0, yp0);
  int outputs = 0;
  const SolverSummary s = CreateSolver(GetParam(), options)
                              ->Solve(bank, 0.0, y0, yp0, times, [&](double t, auto, auto) {
                                ++outputs;
                                if (t >= times[0]) interrupt = true;  // as a signal handler would
                                return true;
                              });
  EXPECT_EQ(s.reason, TerminationReason::kInterrupted) << s.message;
  // Polled every step: the run stops right after the first output, before the second.
  EXPECT_EQ(outputs, 2);
  EXPECT_DOUBLE_EQ(s.t_reached_s, times[0]);
}

TEST_P(Conformance, StopsAtTheWallClockLimit) {
  SolverOptions options = Options(1e-10, 1e-5);
  options.max_wall_time_s = 1e-4;  // far less than the ≥ 0.05 s this run needs at these settings
  const OscillatorBank bank = MakeBank();
  Trajectory trajectory;
  const SolverSummary s = Integrate(*CreateSolver(GetParam(), options), bank, OutputTimes(0.0, 100.0, 10), trajectory);
  EXPECT_EQ(s.reason, TerminationReason::kWallClockLimit) << s.message;
  EXPECT_LT(s.t_reached_s, 100.0);
  // Checked once per step: stopped within a few steps' time of the budget (1 s is generous
  // for a machine shared with two builds).
  EXPECT_LT(s.wall_time_s, 1.0);
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, Conformance, ::testing::ValuesIn(SolverNames()), SolverParamName);

TEST(GenAlpha, HighFrequencyAmplificationIsRhoInfinity) {
  // For hω → ∞ the amplification factor of the generalised-α step tends to ρ∞ (its defining
  // property). At hω = 1e4 the deviation is O(1/(hω)) ≈ 1e-4. Measured as the 40th root of the
  // decay of ‖(x, v/ω)‖ over 40 steps, the eigenvector non-normality (a bounded factor ≲ 10)
  // contributes at most 10^{1/40} − 1 ≈ 6 % — so allow ±0.06 around ρ∞.
  for (double rho : {0.0, 0.5, 0.8}) {
    constexpr double kOmega = 1e4;
    const OscillatorBank bank({kOmega}, 0.0, {1.0}, {0.0});
    SolverOptions options;
    options.rtol = 1e-12;
    options.fixed_step_s = 1.0;
    options.rho_infinity = rho;
    Trajectory trajectory;
    const auto times = OutputTimes(0.0, 40.0, 40);
    const SolverSummary s = Integrate(*CreateSolver("genalpha", options), bank, times, trajectory);
    ASSERT_TRUE(s.Succeeded()) << s.message;
    const auto amplitude = [&](size_t k) { return std::hypot(trajectory.y[k][0], trajectory.y[k][1] / kOmega); };
    const double per_step = std::pow(amplitude(40) / amplitude(0), 1.0 / 40.0);
    EXPECT_NEAR(per_step, rho, 0.06) << "rho_infinity " << rho;
  }
}

TEST(GenAlpha, RefusesWithoutAStep) {
  const OscillatorBank bank = MakeBank();
  const std::string why = CreateSolver("genalpha", SolverOptions{})->Refusal(bank);
  EXPECT_NE(why.find("fixed_step"), std::string::npos) << why;
}

TEST(GenAlpha, RejectsRhoInfinityOutsideTheUnitInterval) {
  SolverOptions options;
  options.rho_infinity = 1.5;
  EXPECT_THROW((void)CreateSolver("genalpha", options), std::invalid_argument);
  options.rho_infinity = -0.1;
  EXPECT_THROW((void)CreateSolver("genalpha", options), std::invalid_argument);
}

TEST(GenAlpha, ComputesConsistentInitialMultipliers) {
  // Given only the differential state (λ = 0, wrong accelerations), the initial Newton iteration
  // recovers λ₀ = m g cos θ₀ / (2L) (derived in GglPendulum, not by the solver). It stops when
  // the change is below 1e-3 tolerance units with a correction that converges linearly at rate
  // O(1/cj) ≪ 1 (cj ≈ 1e4 at h = 1e-4 s); λ is linear in the accelerations it balances, so it
  // is then right to ~1e-3 · rtol relative; require 1e-6 relative, far from the O(1) error of λ = 0.
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  std::vector<double> y0(6), yp0(6);
  pendulum.InitialState(0.0, y0, yp0);
  const double lambda0 = y0[4];
  y0[4] = 0.0;
  yp0[2] = 0.0;
  yp0[3] = 0.0;
  Trajectory trajectory;
  const std::vector<double> times = {0.01};
  const SolverSummary s =
      CreateSolver("genalpha", Options(1e-10, 1e-4))->Solve(pendulum, 0.0, y0, yp0, times, trajectory.Observer());
  ASSERT_TRUE(s.Succeeded()) << s.message;
  EXPECT_NEAR(trajectory.y[0][4], lambda0, 1e-6 * std::abs(lambda0));
}

}  // namespace
}  // namespace shotdyn::test
