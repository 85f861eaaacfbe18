// The least number of Newton iterations a step makes (SolverOptions::newton_min_iterations,
// solvers/ida/refreshing_newton.h). IDA accepts a step's first iterate on a contraction rate
// measured on an earlier step; with a held Newton matrix that leaves part of the predictor's
// error in the solution, step after step (issue 17). Checked on the driven whirl rod against
// its exact first-mode orbit, an answer independent of the code: with two iterations a step
// IDA's BDF2 must reach its own truncation error, with one it does not.
// Here because it needs the shot models (tests/solvers links only the solvers).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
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

// The rod of cases/whirl_rod_driven.toml: steel 1 m × 10 mm, half-sine bow δ0 = 1 mm, pinned.
constexpr double kE = 210e9, kRho = 7850.0, kDiameter = 0.010, kLength = 1.0, kBow = 1e-3;

/// ω1 = (π / L)² √(E I / (ρ A)), with I / A = d² / 16: the pinned rod's first bending mode.
double FirstModeRadS() { return std::pow(std::numbers::pi / kLength, 2) * kDiameter / 4.0 * std::sqrt(kE / kRho); }

/// The exact first-mode orbit w = y + i z of mid-span, spin held at Ω, started as the bowed rod
/// spinning rigidly: w'' + ω1² (w − δ0 e^{iΩt}) = 0, w(0) = δ0, w'(0) = iΩ δ0 (as
/// bench/whirl_driven_rms.py). Shear, rotary inertia and gyroscopic terms shift ω1 by ≈ 6e-5.
std::complex<double> ExactOrbit(double spin, double t) {
  const double w1 = FirstModeRadS(), r = spin / w1;
  const double a = kBow / (1.0 - r * r), bc = kBow - a;
  const double b = bc * (1.0 + r) / 2.0, c = bc * (1.0 - r) / 2.0;
  const std::complex<double> i(0.0, 1.0);
  return a * std::exp(i * spin * t) + b * std::exp(i * w1 * t) + c * std::exp(-i * w1 * t);
}

struct OrbitRun {
  SolverSummary summary;
  double rms_error = 0.0;  // RMS_t |w − w_exact| / RMS_t |w_exact| over the 1 ms outputs
};

OrbitRun RunOrbit(const ShotModel& model, double spin, SolverOptions options) {
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  std::vector<double> times;
  for (int k = 1; k <= 200; ++k) times.push_back(1e-3 * k);  // to 0.2 s, ≈ 4 orbits of ω1
  const size_t iy = ComponentIndex(model, "rod.node[25].py"), iz = ComponentIndex(model, "rod.node[25].pz");
  double num = 0.0, den = 0.0;
  IdaSolver solver(IdaLinearSolverKind::kKlu, options);
  OrbitRun run;
  run.summary = solver.Solve(model, 0.0, y, yp, times, [&](double t, std::span<const double> yy, std::span<const double>) {
    const std::complex<double> exact = ExactOrbit(spin, t);
    num += std::norm(std::complex<double>(yy[iy], yy[iz]) - exact);
    den += std::norm(exact);
    return true;
  });
  EXPECT_TRUE(run.summary.Succeeded()) << run.summary.message;
  run.rms_error = std::sqrt(num / den);
  return run;
}

// The setting: spin at half the first whirling speed, steps held at 0.5 ms (about 400
// in 0.2 s), 50 elements. rtol 1e-3 keeps the error test from cutting the steps; the turn
// bound keeps the held matrix from failing Newton (jacobian_turn_bound_test.cpp).
TEST(NewtonMinIterationsTest, TwoIterationsAStepGiveBdf2sOwnErrorOnTheWhirlOrbit) {
  const double spin = 0.5 * FirstModeRadS();
  const std::string rate = std::to_string(spin);
  const ShotModel model(ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/whirl_rod_driven.toml", SolverNames(),
                                     {{"part.rod.elements", "50"}, {"spin_drive.0.spin_rate", rate},
                                      {"initial.spin_rate", rate}}));
  SolverOptions options = WithRtol(SolverOptions{}, 1e-3);
  options.max_step_s = 5e-4;
  options.initial_step_s = 1e-4;
  options.jacobian_max_turn_rad = 0.05;
  const OrbitRun one = RunOrbit(model, spin, options);
  options.newton_min_iterations = 2;
  const OrbitRun two = RunOrbit(model, spin, options);

  // Constant-step BDF2 on the first-mode equation itself gives 0.386 % at h = 0.5 ms (the
  // two-state loop of docs/solvers.md). The FE model converged is within 0.03 % of the exact
  // orbit. So 0.5 %, the target, allows both with room for the start-up's few steps
  // at order 1 (measured 0.413 %).
  EXPECT_LT(two.rms_error, 5e-3);
  // IDA's own rule leaves the predictor's error in: measured 0.996 %, 2.4× the above. 0.7 %
  // sits between the two, so a change that made the option do nothing fails here.
  EXPECT_GT(one.rms_error, 7e-3);
  // The same steps (the error test does not cut them at rtol 1e-3; measured 403 each), no
  // Newton failure after the start (measured 0), and every step iterating twice: measured 806
  // iterations for 403 steps (a first correction below 1e-4 of the tolerance may still stop
  // at one, hence 1.9 rather than 2).
  EXPECT_EQ(two.summary.steps, one.summary.steps);
  EXPECT_LE(two.summary.convergence_failures, 2);
  EXPECT_GE(static_cast<double>(two.summary.newton_iterations), 1.9 * static_cast<double>(two.summary.steps));
  EXPECT_LT(static_cast<double>(one.summary.newton_iterations), 1.5 * static_cast<double>(one.summary.steps));
}

}  // namespace
}  // namespace shotdyn
