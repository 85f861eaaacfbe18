// A planar pendulum in stabilised index-2 (GGL) form: algebraic multipliers, IDASetId /
// IDASetSuppressAlg and IDACalcIC. Checked against the exact large-amplitude period
// T = 4 √(L/g) K(sin(θ₀/2)), the conserved energy and the constraint itself.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

constexpr double kLength_m = 1.5;
constexpr double kMass_kg = 2.0;
constexpr double kGravity_m_s2 = 9.81;
// 2 rad ≈ 115°: far from the small-angle regime. The exact period is 33 % longer than
// 2π√(L/g), so the period check cannot pass with a linearised or wrong model.
constexpr double kTheta0_rad = 2.0;
constexpr double kRtol = 1e-8;

double ExactPeriod() { return 4.0 * std::sqrt(kLength_m / kGravity_m_s2) * EllipticK(std::sin(kTheta0_rad / 2.0)); }

SolverOptions PendulumOptions() {
  SolverOptions options;
  options.rtol = kRtol;
  options.atol_position_m = 1e-10;   // 1e-2 · rtol · L: rtol governs
  options.atol_velocity_m_s = 1e-10;
  return options;
}

TEST(EllipticReference, MatchesTabulatedValues) {
  // The reference is itself code: check it against known values. K(0) = π/2;
  // K(1/√2) = Γ(1/4)² / (4√π) = 1.854074677301372 (A&S 17.3.34 lemniscatic case).
  // The AGM converges quadratically to rounding: 1e-14 relative.
  EXPECT_NEAR(EllipticK(0.0), std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(EllipticK(std::sqrt(0.5)), 1.854074677301372, 1e-14);
  // Small amplitudes recover 2π√(L/g) with the first correction (1 + θ₀²/16).
  const double theta = 0.01;
  EXPECT_NEAR(4.0 * EllipticK(std::sin(theta / 2.0)) / (2.0 * std::numbers::pi), 1.0 + theta * theta / 16.0, 1e-9);
}

TEST(GglPendulumSystem, JacobianMatchesDifferences) {
  // Guards the test system: residual quadratic in the state, so central differences with
  // h = 1e-6 are exact up to rounding (~1e-10 relative); allow 1e-7.
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  EXPECT_TRUE(JacobianMatchesDifferences(pendulum, 0.0, {0.9, -1.2, 0.4, 0.3, 1.7, 0.05},
                                         {0.4, 0.3, -1.0, 2.0, 0.0, 0.0}, 120.0, 1e-7));
}

class PendulumTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PendulumTest, KeepsConstraintEnergyAndExactPeriod) {
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  const double period = ExactPeriod();
  auto solver = CreateSolver(GetParam(), PendulumOptions());
  Trajectory trajectory;
  const auto times = OutputTimes(0.0, 5.0 * period + 0.1, 5000);  // ≈ 1000 outputs per period
  const SolverSummary summary = Integrate(*solver, pendulum, times, trajectory);
  ASSERT_TRUE(summary.Succeeded()) << summary.message;

  const double energy0 = pendulum.Energy(trajectory.y.front());
  const double energy_scale = kMass_kg * kGravity_m_s2 * kLength_m;
  double constraint_error = 0.0;
  double energy_error = 0.0;
  std::vector<double> crossings;  // x = 0 passages from x > 0 to x ≤ 0: once per period
  for (size_t k = 0; k < trajectory.t.size(); ++k) {
    constraint_error = std::max(constraint_error, std::abs(pendulum.Constraint(trajectory.y[k])));
    energy_error = std::max(energy_error, std::abs(pendulum.Energy(trajectory.y[k]) - energy0));
    if (k > 0 && trajectory.y[k - 1][0] > 0.0 && trajectory.y[k][0] <= 0.0) {
      // Linear interpolation at the bottom, where x'' = −2xλ/m vanishes with x: the
      // interpolation error is O(Δt³), ~1e-9 T for Δt = T/1000, negligible here.
      const double x0 = trajectory.y[k - 1][0];
      const double x1 = trajectory.y[k][0];
      crossings.push_back(trajectory.t[k - 1] + (trajectory.t[k] - trajectory.t[k - 1]) * x0 / (x0 - x1));
    }
  }

  // Constraint: IDA solves g(q) = 0 at every step to Newton accuracy, but the outputs are
  // interpolated between steps, and the interpolant only satisfies g to its own local error,
  // ~rtol·|q| per coordinate, i.e. |g| ~ 2L·rtol·L. Allow 100× that: 100·rtol·L² = 2.25e-6 m².
  // A drifting (index-1, unstabilised) formulation would grow far beyond it over 5 periods.
  EXPECT_LT(constraint_error, 100.0 * kRtol * kLength_m * kLength_m);

  // Energy is not built in: BDF is dissipative, so E drifts with the accumulated global error,
  // which grows at most like N·rtol relative over the N ≈ 7000 steps of this run (≈ 7e-5).
  // Require 1e-4 of m g L: a wrong multiplier sign or missing Gᵀλ term breaks it at O(1).
  EXPECT_LT(energy_error, 1e-4 * energy_scale);

  // Period: released from rest at θ₀, the mass first passes the bottom at T/4, then once per
  // period. The crossing times carry the phase error, bounded as above by ≈ N·rtol ≈ 7e-5 of a
  // period at the end of the run; averaged over the 4 periods between the first and last
  // crossings that is ≈ 2e-5 T per period. (Small-angle theory would be off by 33 %.)
  ASSERT_EQ(crossings.size(), 5u);
  const double measured_period = (crossings.back() - crossings.front()) / 4.0;
  EXPECT_NEAR(measured_period, period, 2e-5 * period);
  EXPECT_NEAR(crossings.front(), period / 4.0, 2e-5 * period);
}

TEST_P(PendulumTest, ComputesConsistentInitialConditions) {
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  std::vector<double> y0(6), yp0(6);
  pendulum.InitialState(0.0, y0, yp0);
  const std::vector<double> consistent_y = y0;
  const std::vector<double> consistent_yp = yp0;
  // Give IDACalcIC only the differential state: wrong multiplier and accelerations.
  y0[4] = 0.0;
  yp0[2] = 0.0;
  yp0[3] = 0.0;

  SolverOptions options = PendulumOptions();
  options.compute_initial_conditions = true;
  Trajectory trajectory;
  const std::vector<double> times = {0.01};
  const SolverSummary summary =
      CreateSolver(GetParam(), options)->Solve(pendulum, 0.0, y0, yp0, times, trajectory.Observer());
  ASSERT_TRUE(summary.Succeeded()) << summary.message;
  ASSERT_FALSE(trajectory.y.empty());

  // Reference: λ₀ = m g cos θ₀ / (2L), v'₀ = −(2λ₀/m) q₀ − g ŷ (derived in GglPendulum, not by IDA).
  // IDACalcIC stops its Newton iteration when the weighted correction of y' is below
  // 0.0033 (epiccon), weights 1/(rtol|y'| + atol): an absolute accuracy of ~3e-10 on
  // |v'| ≈ 9. λ follows linearly from v'. Require 1e-7 relative: three orders of margin.
  const double lambda0 = consistent_y[4];
  EXPECT_NEAR(trajectory.y[0][4], lambda0, 1e-7 * std::abs(lambda0));
  EXPECT_NEAR(trajectory.yp[0][2], consistent_yp[2], 1e-7 * kGravity_m_s2);
  EXPECT_NEAR(trajectory.yp[0][3], consistent_yp[3], 1e-7 * kGravity_m_s2);
  // YA_YDP_INIT keeps the differential y as given.
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(trajectory.y[0][i], consistent_y[i]) << "component " << i;
}

TEST_P(PendulumTest, WithoutIcComputationTheGivenStateIsReported) {
  // compute_initial_conditions = false must leave (y0, y'0) alone at t0; the consistent
  // state from InitialState then integrates fine.
  const GglPendulum pendulum(kLength_m, kMass_kg, kGravity_m_s2, kTheta0_rad);
  std::vector<double> y0(6), yp0(6);
  pendulum.InitialState(0.0, y0, yp0);
  SolverOptions options = PendulumOptions();
  options.compute_initial_conditions = false;
  Trajectory trajectory;
  const std::vector<double> times = {0.1};
  const SolverSummary summary =
      CreateSolver(GetParam(), options)->Solve(pendulum, 0.0, y0, yp0, times, trajectory.Observer());
  ASSERT_TRUE(summary.Succeeded()) << summary.message;
  EXPECT_EQ(trajectory.y.front(), y0);
  EXPECT_EQ(trajectory.yp.front(), yp0);
}

INSTANTIATE_TEST_SUITE_P(Ida, PendulumTest, ::testing::Values("ida-klu", "ida-dense"), SolverParamName);

}  // namespace
}  // namespace shotdyn::test
