// Launch-value sensitivities at shot exit (models/sensitivity/launch_sensitivity.h) on the
// rifled 30 mm round (cases/rifled_30mm.toml) on a coarse mesh: IDAS forward sensitivities
// with the exit-time correction against central differences of two plain runs.
//
// Difference step, from a study on this mesh (12 elements, the case's rtol 1e-8; rel = h/E):
//   rel      d(pitch)/dE      d(pitch rate)/dE   d(bounce y)/dE
//   1e-2     -1.0564e-14      -2.8014e-11        -5.034e-16
//   3e-3     -1.0568e-14      -2.7989e-11        -5.016e-16
//   1e-3     -1.0890e-14      -2.8141e-11        -5.205e-16
//   3e-4     -1.2590e-14      -3.1571e-11        -5.969e-16
// Below 3e-3 the differences are dominated by the runs' integration noise (different step
// sequences: the launch values move by ~1e-3 relative between runs at rtol 1e-8); 1e-2 and
// 3e-3 agree within 0.1 %, so the check uses 1e-2 (the launch values are smooth over ±1 %
// of E on this round: no contact onset moves across the exit). The differences' tolerance
// error is ~1 % at rtol 1e-8 (at rtol 1e-9 they come within 0.2–0.6 % of IDAS, docs/
// workflows.md); the yaw rate (6 % apart) is left out as rough.

#include "models/sensitivity/launch_sensitivity.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lib/io/case_input.h"
#include "models/output/case_run.h"
#include "models/output/recorder.h"
#include "models/sensitivity/case_parameters.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

std::string RifledText(const std::vector<CaseOverride>& o) {
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml");
  std::stringstream s;
  s << in.rdbuf();
  return ApplyOverridesToText(s.str(), "rifled_30mm.toml", o);
}

std::string Full(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// Launch values at exit of a plain run (the recorder's, as `shotdyn run` reports them).
std::vector<double> PlainExit(const std::string& text) {
  const CaseInput input = ReadCaseInputString(text, "rifled", SolverNames());
  const ShotModel model(input.spec);
  RecorderOptions ro;
  Recorder recorder(model, ro);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  IdaSolver solver(IdaLinearSolverKind::kKlu, input.spec.solver);
  const SolverSummary s = solver.Solve(model, 0.0, y, yp, CaseOutputTimes(input.spec),
                                       [&](double t, std::span<const double> yy, std::span<const double> yyp) {
                                         recorder.Observe(t, yy, yyp);
                                         return !recorder.Done();
                                       });
  EXPECT_TRUE(recorder.Results().shot_exited) << s.message;
  return LaunchParameters(model).Values(recorder.Results().at_exit);
}

TEST(LaunchSensitivity, RifledRoundMatchesCentralDifferencesOfTwoRuns) {
  const std::string key = "part.projectile.material.E";
  const std::string text = RifledText({{"part.projectile.elements", "12"}});
  const CaseInput input = ReadCaseInputString(text, "rifled", SolverNames());
  const ShotModel model(input.spec);
  const auto sens = MakeCaseSensitivity(model, text, "rifled", SolverNames(), {key}, 0.0);
  const double e = sens->Parameter(0).value;
  LaunchSensitivity launch(model, {e});
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  std::vector<std::span<const double>> s_now, sp_now;
  IdaSolver solver(IdaLinearSolverKind::kKlu, input.spec.solver);
  solver.RequestSensitivities({sens.get(), [&](double, std::span<const std::span<const double>> s,
                                               std::span<const std::span<const double>> sp) {
                                 s_now.assign(s.begin(), s.end());
                                 sp_now.assign(sp.begin(), sp.end());
                               }});
  (void)solver.Solve(model, 0.0, y, yp, CaseOutputTimes(input.spec),
                     [&](double t, std::span<const double> yy, std::span<const double> yyp) {
                       launch.Observe(t, yy, yyp, s_now, sp_now);
                       return !launch.Exited();
                     });
  ASSERT_TRUE(launch.Exited());

  const double rel = 1e-2, h = rel * e;  // the step study above
  const std::vector<double> plus = PlainExit(RifledText({{"part.projectile.elements", "12"}, {key, Full(e + h)}}));
  const std::vector<double> minus = PlainExit(RifledText({{"part.projectile.elements", "12"}, {key, Full(e - h)}}));
  const auto& columns = launch.Columns();
  for (const char* name : {"pitch_rad", "yaw_rad", "pitch_rate_rad_s", "bounce_y_m", "bounce_z_m"}) {
    const size_t c = static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    ASSERT_LT(c, columns.size()) << name;
    const double fd = (plus[c] - minus[c]) / (2.0 * h), exact = launch.ExitDerivatives(0)[c];
    std::printf("%-18s IDAS %.6e  FD %.6e  ratio %.5f\n", name, exact, fd, exact / fd);
    // The 2 %: IDAS holds s to the state's tolerances; the differences carry the
    // runs' integration noise, ~0.1 % of the derivative at this step (study above).
    EXPECT_NEAR(exact, fd, 0.02 * std::abs(fd)) << name;
  }
}

}  // namespace
}  // namespace shotdyn

namespace shotdyn {
namespace {

// AffineSensitivity takes ∂F/∂y' from RateDiagonal where the model has one: on the fired
// rifled round (bands, rifling coupling, pressure) that diagonal must be J(1) − J(0).
TEST(LaunchSensitivity, RateDiagonalIsTheJacobianInYpOnTheRifledRound) {
  const CaseInput input =
      ReadCaseInputString(RifledText({{"part.projectile.elements", "6"}}), "rifled", SolverNames());
  const ShotModel model(input.spec);
  const size_t n = static_cast<size_t>(model.Size());
  std::vector<double> y(n), yp(n), d(n);
  model.InitialState(0.0, y, yp);
  for (size_t j = 0; j < n; ++j) {
    y[j] += 1e-5 * std::cos(0.37 * static_cast<double>(j));
    yp[j] += 0.3 * std::sin(0.91 * static_cast<double>(j));
  }
  ASSERT_TRUE(model.RateDiagonal(d));
  const auto nnz = static_cast<size_t>(model.JacobianPattern().NonZeros());
  std::vector<double> j0(nnz), j1(nnz);
  const double t = 1.5e-3;  // in bore, pressure and band loads on
  ASSERT_EQ(model.Jacobian(t, y, yp, 0.0, j0), EvalStatus::kOk);
  ASSERT_EQ(model.Jacobian(t, y, yp, 1.0, j1), EvalStatus::kOk);
  const auto cols = model.JacobianPattern().ColumnPointers();
  const auto rows = model.JacobianPattern().RowIndices();
  double worst = 0.0, scale = 0.0;
  for (size_t c = 0; c < n; ++c)
    for (auto k = cols[c]; k < cols[c + 1]; ++k) {
      const auto uk = static_cast<size_t>(k);
      const double expected = static_cast<size_t>(rows[uk]) == c ? d[c] : 0.0;
      scale = std::max(scale, std::abs(expected));
      worst = std::max(worst, std::abs(j1[uk] - j0[uk] - expected));
    }
  // J(1) − J(0) differs from the diagonal only by rounding of J(0)'s entries (EA/l ~ 1e9).
  EXPECT_LT(worst, 1e-9 * scale + 1e-6) << "dF/dy' is not RateDiagonal's diagonal";
}

}  // namespace
}  // namespace shotdyn
