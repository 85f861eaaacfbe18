// The kinematically reduced Newton solve (solvers/ida/reduced_klu.h, kinematic_schur.h)
// against KLU on the whole matrix, on real Newton matrices J = ∂F/∂y + cj ∂F/∂y' of fired
// rounds: states taken from an IDA run in bore, cj over IDA's range. The reduction is exact
// algebra, so the two solutions may differ only by rounding; and it must find every node's
// position and orientation rows block-diagonal (else it keeps them and is slower, not wrong).
// Here because it needs the shot models (tests/solvers links only the solvers).

#include "solvers/ida/reduced_klu.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "lib/io/case_input.h"
#include "lib/io/case_reader.h"
#include "models/sensitivity/case_parameters.h"
#include "models/energy/energy_audit_system.h"
#include "models/shot/shot_model.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

CaseSpec Case(const std::string& file, std::vector<CaseOverride> overrides) {
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/" + file, SolverNames(), overrides);
}

std::vector<bool> Kinematic(const DaeSystem& system) {
  std::vector<bool> c(static_cast<size_t>(system.Size()));
  for (size_t i = 0; i < c.size(); ++i)
    c[i] = system.Kinds()[i] == ComponentKind::kPosition || system.Kinds()[i] == ComponentKind::kOrientation;
  return c;
}

struct State {
  double t = 0.0;
  std::vector<double> y, yp;
};

/// States of a plain IDA + KLU run at `times` (the solver under test is not involved).
std::vector<State> StatesOf(const DaeSystem& system, std::vector<double> times) {
  std::vector<double> y(static_cast<size_t>(system.Size())), yp(y.size());
  system.InitialState(0.0, y, yp);
  SolverOptions options;
  options.rtol = 1e-5;
  options.newton_linear_solver = NewtonLinearSolver::kKlu;
  IdaSolver solver(IdaLinearSolverKind::kKlu, options);
  std::vector<State> states;
  const SolverSummary s = solver.Solve(system, 0.0, y, yp, times,
                                       [&](double t, std::span<const double> yy, std::span<const double> yyp) {
                                         if (t > 0.0) states.push_back({t, {yy.begin(), yy.end()}, {yyp.begin(), yyp.end()}});
                                         return true;
                                       });
  EXPECT_TRUE(s.Succeeded()) << s.message;
  return states;
}

/// Largest |J x − b| of a row over the largest term |J_ik x_k| or |b_i| of that row: the
/// componentwise backward error, blind to the rows' very different scales.
double BackwardError(const CscPattern& p, std::span<const double> j, std::span<const double> x, std::span<const double> b) {
  const auto n = static_cast<size_t>(p.Cols());
  std::vector<double> r(b.begin(), b.end()), scale(n);
  for (size_t i = 0; i < n; ++i) scale[i] = std::abs(b[i]);
  for (size_t c = 0; c < n; ++c)
    for (auto k = p.ColumnPointers()[c]; k < p.ColumnPointers()[c + 1]; ++k) {
      const auto i = static_cast<size_t>(p.RowIndices()[static_cast<size_t>(k)]);
      const double term = j[static_cast<size_t>(k)] * x[c];
      r[i] -= term;
      scale[i] = std::max(scale[i], std::abs(term));
    }
  double worst = 0.0;
  for (size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(r[i]) / (scale[i] + 1e-300));
  return worst;
}

/// Solves J x = b with the reduction and with KLU on the whole J, for each state and cj;
/// returns the worst relative difference of the solutions, per component kind.
void ExpectSameSolutions(const DaeSystem& system, const std::vector<State>& states, const char* what) {
  const CscPattern& pattern = system.JacobianPattern();
  ReducedKlu reduced(pattern, Kinematic(system), 0);
  ReducedKlu full(pattern, std::vector<bool>(static_cast<size_t>(system.Size()), false), 0);
  ASSERT_EQ(full.ReducedSize(), static_cast<size_t>(system.Size()));
  const size_t n = static_cast<size_t>(system.Size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values(static_cast<size_t>(pattern.NonZeros())), b(n), x_red(n), x_full(n);
  for (const State& s : states) {
    // cj = α/h: IDA's steps here run from ~0.1 µs (pressure rise) to ~100 µs.
    for (const double cj : {1e4, 1e6, 1e7}) {
      ASSERT_EQ(system.Jacobian(s.t, s.y, s.yp, cj, values), EvalStatus::kOk);
      for (double& v : b) v = u(rng);
      ASSERT_EQ(reduced.Setup(values), 0);
      ASSERT_EQ(full.Setup(values), 0);
      ASSERT_EQ(reduced.Solve(b, x_red), 0);
      ASSERT_EQ(full.Solve(b, x_full), 0);
      // Per kind, relative to the largest |x| of that kind: positions and angular velocities
      // differ by many orders of magnitude in one solution, so one global norm would hide the
      // small kinds.
      double worst = 0.0;
      for (const ComponentKind kind : {ComponentKind::kPosition, ComponentKind::kVelocity, ComponentKind::kOrientation,
                                       ComponentKind::kAngularVelocity, ComponentKind::kMultiplier, ComponentKind::kEnergy}) {
        double diff = 0.0, size = 0.0;
        for (size_t i = 0; i < n; ++i) {
          if (system.Kinds()[i] != kind) continue;
          diff = std::max(diff, std::abs(x_red[i] - x_full[i]));
          size = std::max(size, std::abs(x_full[i]));
        }
        if (size > 0.0) worst = std::max(worst, diff / size);
      }
      const double backward_red = BackwardError(pattern, values, x_red, b);
      const double backward_full = BackwardError(pattern, values, x_full, b);
      std::printf("%s t = %.2e s, cj = %.0e: solutions differ by %.2e (per kind); backward error reduced %.2e, full %.2e\n",
                  what, s.t, cj, worst, backward_red, backward_full);
      // Rounding only: both solves are backward stable here (backward errors ~1e-16, printed),
      // and the difference is their forward error, which the conditioning of J amplifies;
      // measured ≤ 3e-13 on these matrices (the worst at cj = 1e4, where J is least diagonal),
      // ~1e-15 at IDA's usual cj ≥ 1e6. A wrong block, a missed fill entry or a sign shows at O(1).
      EXPECT_LT(worst, 1e-11) << what << " t = " << s.t << " cj = " << cj;
      EXPECT_LT(backward_red, 1e-12) << what << " t = " << s.t << " cj = " << cj;
    }
  }
}

size_t KinematicCount(const DaeSystem& system) {
  const std::vector<bool> c = Kinematic(system);
  return static_cast<size_t>(std::count(c.begin(), c.end(), true));
}

TEST(ReducedKluTest, FiredRoundEliminatesEveryNodesPositionAndOrientationAndSolvesLikeKlu) {
  const ShotModel model(Case("apfsds_120mm.toml", {{"part.penetrator.elements", "40"}, {"part.sabot.elements", "12"}}));
  const ReducedKlu reduced(model.JacobianPattern(), Kinematic(model), 0);
  // 7 of 13 per node: S keeps v and ω (6 per node), which is what makes it smaller.
  EXPECT_EQ(reduced.Schur().CandidatesKept(), 0u);
  EXPECT_EQ(reduced.Schur().EliminatedCount(), KinematicCount(model));
  EXPECT_EQ(KinematicCount(model) * 13, static_cast<size_t>(model.Size()) * 7);
  // Per node, 3 position blocks (1×1) and 1 orientation block (4×4), numbered consecutively;
  // the node's four blocks feed the same J_RE rows, so they are one panel (kinematic_schur.h).
  const size_t nodes = static_cast<size_t>(model.Size()) / 13;
  std::printf("fired round: %zu nodes, %zu blocks, %zu panels\n", nodes, reduced.Schur().BlockCount(),
              reduced.Schur().PanelCount());
  EXPECT_EQ(reduced.Schur().BlockCount(), 4 * nodes);
  EXPECT_EQ(reduced.Schur().PanelCount(), nodes);
  std::printf("fired round: %d unknowns, %lld non-zeros; reduced %zu unknowns, %lld non-zeros\n", model.Size(),
              static_cast<long long>(model.JacobianPattern().NonZeros()), reduced.ReducedSize(),
              static_cast<long long>(reduced.Schur().ReducedPattern().NonZeros()));
  // Pressure rise, bands and interface loaded, near exit.
  ExpectSameSolutions(model, StatesOf(model, {0.5e-3, 2e-3, 5e-3}), "fired round");
}

TEST(ReducedKluTest, EnergyAuditWorkStatesStayInTheReducedSystem) {
  const ShotModel model(Case("apfsds_120mm.toml", {{"part.penetrator.elements", "20"}, {"part.sabot.elements", "6"}}));
  const EnergyAuditSystem audit(model);
  const ReducedKlu reduced(audit.JacobianPattern(), Kinematic(audit), 0);
  EXPECT_EQ(reduced.Schur().CandidatesKept(), 0u);
  EXPECT_EQ(reduced.ReducedSize(), static_cast<size_t>(audit.Size()) - KinematicCount(audit));
  ExpectSameSolutions(audit, StatesOf(audit, {1e-3, 3e-3}), "energy audit");
}

TEST(ReducedKluTest, ConstraintPinsAndSpinDriveMultipliersStayInTheReducedSystem) {
  const ShotModel model(Case("whirl_rod_driven.toml", {}));
  ASSERT_TRUE(model.HasAlgebraic());
  const ReducedKlu reduced(model.JacobianPattern(), Kinematic(model), 0);
  EXPECT_EQ(reduced.Schur().CandidatesKept(), 0u);
  EXPECT_EQ(reduced.Schur().EliminatedCount(), KinematicCount(model));
  ExpectSameSolutions(model, StatesOf(model, {2e-3, 1e-2}), "driven whirl rod");
}

/// The whole IDA run with each linear solver: the Newton iterates differ only by rounding, so
/// the steps and the launch state agree to far below the tolerance.
TEST(ReducedKluTest, IdaRunOfTheFiredRoundIsTheSameWithEitherLinearSolver) {
  const ShotModel model(Case("apfsds_120mm.toml", {{"part.penetrator.elements", "40"}, {"part.sabot.elements", "12"}}));
  std::vector<double> end[2];
  SolverSummary summary[2];
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
    model.InitialState(0.0, y, yp);
    SolverOptions options;
    options.rtol = 1e-6;
    options.newton_linear_solver = variant == 0 ? NewtonLinearSolver::kKlu : NewtonLinearSolver::kKluReduced;
    IdaSolver solver(IdaLinearSolverKind::kKlu, options);
    summary[variant] = solver.Solve(model, 0.0, y, yp, std::vector<double>{4e-3},
                                    [&](double, std::span<const double> yy, std::span<const double>) {
                                      end[variant].assign(yy.begin(), yy.end());
                                      return true;
                                    });
    ASSERT_TRUE(summary[variant].Succeeded()) << summary[variant].message;
  }
  std::printf("steps klu %ld, klu-reduced %ld; Newton iterations %ld / %ld\n", summary[0].steps, summary[1].steps,
              summary[0].newton_iterations, summary[1].newton_iterations);
  // Rounding-level differences can flip a step-size decision now and then; 1 % of the steps is
  // far below what a wrong Newton direction would cost (convergence failures, many more steps).
  EXPECT_NEAR(static_cast<double>(summary[1].steps), static_cast<double>(summary[0].steps), 0.01 * static_cast<double>(summary[0].steps));
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < end[0].size(); ++i)
    if (model.Kinds()[i] == ComponentKind::kVelocity) {
      worst = std::max(worst, std::abs(end[1][i] - end[0][i]));
      scale = std::max(scale, std::abs(end[0][i]));
    }
  // Velocities at 4 ms (≈ 1100 m/s axial): the two runs agree to well inside rtol 1e-6 times that.
  EXPECT_LT(worst, 1e-7 * scale);
}

/// IDAS' staggered sensitivity corrector solves with the state's linear solver: with the
/// reduced one the sensitivities must come out as with KLU on the whole matrix.
TEST(ReducedKluTest, IdasSensitivitiesAreTheSameWithEitherLinearSolver) {
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml");
  std::stringstream text;
  text << in.rdbuf();
  const CaseInput input = ReadCaseInputString(text.str(), "rifled", SolverNames(), {{"part.projectile.elements", "6"}});
  const ShotModel model(input.spec);
  const auto sens = MakeCaseSensitivity(model, input.text, "rifled", SolverNames(), {"part.projectile.material.E"}, 0.0);
  std::vector<double> s_end[2];
  long steps[2] = {0, 0};
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
    model.InitialState(0.0, y, yp);
    SolverOptions options = input.spec.solver;
    options.newton_linear_solver = variant == 0 ? NewtonLinearSolver::kKlu : NewtonLinearSolver::kKluReduced;
    IdaSolver solver(IdaLinearSolverKind::kKlu, options);
    solver.RequestSensitivities({sens.get(), [&](double, std::span<const std::span<const double>> s,
                                                 std::span<const std::span<const double>>) {
                                   s_end[variant].assign(s[0].begin(), s[0].end());
                                 }});
    const SolverSummary summary = solver.Solve(model, 0.0, y, yp, std::vector<double>{1e-4},
                                               [](double, std::span<const double>, std::span<const double>) { return true; });
    ASSERT_TRUE(summary.Succeeded()) << summary.message;
    steps[variant] = summary.steps;
  }
  std::printf("sensitivity runs: steps klu %ld, klu-reduced %ld\n", steps[0], steps[1]);
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < s_end[0].size(); ++i)
    if (model.Kinds()[i] == ComponentKind::kVelocity) {
      worst = std::max(worst, std::abs(s_end[1][i] - s_end[0][i]));
      scale = std::max(scale, std::abs(s_end[0][i]));
    }
  ASSERT_GT(scale, 0.0);
  // ∂v/∂E at 0.1 ms (pressure rising, bands engaged): IDAS holds it to the state's rtol 1e-8 (the case's); runs that differ by
  // rounding in every Newton solve agree far inside 1e-5 of its size.
  EXPECT_LT(worst, 1e-5 * scale) << "largest ∂v/∂E " << scale;
}

}  // namespace
}  // namespace shotdyn
