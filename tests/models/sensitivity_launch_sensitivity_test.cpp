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

#include <algorithm>
#include <cctype>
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

/// An IDAS run of the case's model from its initial state with the sensitivities `sens`;
/// calls `observe(t, y, y', s, s')` at every output (false stops the run).
template <class Observe>
SolverSummary SolveWithSensitivity(const ShotModel& model, const CaseSpec& spec, const AffineSensitivity& sens,
                                   const std::vector<double>& times, Observe observe) {
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  std::vector<std::span<const double>> s_now, sp_now;
  IdaSolver solver(IdaLinearSolverKind::kKlu, spec.solver);
  solver.RequestSensitivities({&sens, [&](double, std::span<const std::span<const double>> s,
                                          std::span<const std::span<const double>> sp) {
                                 s_now.assign(s.begin(), s.end());
                                 sp_now.assign(sp.begin(), sp.end());
                               }});
  return solver.Solve(model, 0.0, y, yp, times, [&](double t, std::span<const double> yy, std::span<const double> yyp) {
    return observe(t, yy, yyp, s_now, sp_now);
  });
}

/// The same at the case's output times, observed by `launch` until the shot has left the bore.
void SolveUntilExit(const ShotModel& model, const CaseSpec& spec, const AffineSensitivity& sens,
                    LaunchSensitivity& launch) {
  (void)SolveWithSensitivity(model, spec, sens, CaseOutputTimes(spec),
                             [&](double t, std::span<const double> yy, std::span<const double> yyp,
                                 const std::vector<std::span<const double>>& s,
                                 const std::vector<std::span<const double>>& sp) {
                               launch.Observe(t, yy, yyp, s, sp);
                               return !launch.Exited();
                             });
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
  SolveUntilExit(model, input.spec, *sens, launch);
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

namespace shotdyn {
namespace {

// The keys with exact tangents (models/sensitivity/tangent_models.h) against central
// differences of two runs, on the rifled round at 12 elements (IDAS at the case's rtol 1e-8,
// error test on; the differences at rtol 1e-10, whose run-to-run noise is ~1e-6 relative).

/// IDAS sensitivities of `key` for the case text; calls `observe(t, y, s)` at every output.
template <class Observe>
void RunWithSensitivity(const std::string& text, const std::string& key, const std::vector<double>& times,
                        Observe observe, double* value = nullptr,
                        JacobianActionMethod method = JacobianActionMethod::kCentralDifference) {
  const CaseInput input = ReadCaseInputString(text, "rifled", SolverNames());
  const ShotModel model(input.spec);
  const auto sens = MakeCaseSensitivity(model, text, "rifled", SolverNames(), {key}, 0.0, method);
  if (value != nullptr) *value = sens->Parameter(0).value;
  const SolverSummary summary = SolveWithSensitivity(
      model, input.spec, *sens, times,
      [&](double t, std::span<const double> yy, std::span<const double> yyp,
          const std::vector<std::span<const double>>& s, const std::vector<std::span<const double>>& sp) {
        return observe(model, t, yy, yyp, s, sp);
      });
  ASSERT_TRUE(summary.Succeeded()) << summary.message;
}

/// The state at t of a plain run.
std::vector<double> PlainState(const std::string& text, double t) {
  const CaseInput input = ReadCaseInputString(text, "rifled", SolverNames());
  const ShotModel model(input.spec);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size()), out;
  model.InitialState(0.0, y, yp);
  IdaSolver solver(IdaLinearSolverKind::kKlu, input.spec.solver);
  const std::vector<double> times = {t};
  const SolverSummary s = solver.Solve(model, 0.0, y, yp, times, [&](double, std::span<const double> yy,
                                                                  std::span<const double>) {
    out.assign(yy.begin(), yy.end());
    return true;
  });
  EXPECT_TRUE(s.Succeeded()) << s.message;
  return out;
}

struct StateKey {
  const char* key;
  double h;          // the difference step
  bool tight_atol;   // absolute tolerances / 1000 (see below)
  JacobianActionMethod method = JacobianActionMethod::kCentralDifference;
};

class TangentStateSensitivity : public ::testing::TestWithParam<StateKey> {};

// The state's sensitivity at 1 ms, before the bourrelet's first contact (1.07 ms): the
// transverse positions and velocities of every node, s against central differences of two
// runs at ±h and at ±h/3. The launch values at exit are rough in ν on this round (at rtol
// 1e-10 the pitch rate's secant slope over ±0.0025 of ν is 0.63, over ±0.00125 0.46 and 0.81
// on either side: contact onsets moving), so ν is checked where the dependence is smooth;
// the two steps agreeing within 0.5 % shows that it is (truncation and noise both small).
// Measured: ν 0.17 % / 0.18 % (positions / velocities; steps 0.21 %), tilt about z 0.00 %.
TEST_P(TangentStateSensitivity, MatchesCentralDifferencesOfTwoRunsBeforeContact) {
  const StateKey sk = GetParam();
  const double t = 1.0e-3;
  const std::vector<CaseOverride> mesh = {{"part.projectile.elements", "12"}, {"run.t_end", "1.0e-3"}};
  std::vector<double> s_end;
  double p = 0.0;
  // Both IDAS and the differences at rtol 1e-10. The ν-sensitivity of the positions at 1 ms
  // (2e-7 m per unit ν, 6e-8 m in p s) is only ~60 times the case's atol_position = 1e-9 m:
  // with it, IDAS and the differences both carry ~2 % (measured: 1.7 % apart, and the
  // differences 7 % from those at the tighter atol), so ν is run with atol / 1000.
  std::vector<CaseOverride> tight = mesh;
  tight.push_back({"solver.rtol", "1e-10"});
  if (sk.tight_atol)
    tight.insert(tight.end(), {{"solver.atol_position", "1e-12"}, {"solver.atol_velocity", "1e-8"},
                               {"solver.atol_angular_velocity", "1e-5"}});
  RunWithSensitivity(
      RifledText(tight), sk.key, {t},
      [&](const ShotModel&, double, std::span<const double>, std::span<const double>,
          const std::vector<std::span<const double>>& s, const std::vector<std::span<const double>>&) {
        s_end.assign(s[0].begin(), s[0].end());
        return true;
      },
      &p, sk.method);
  ASSERT_FALSE(s_end.empty());
  auto fd = [&](double h) {
    std::vector<CaseOverride> plus = tight, minus = tight;
    plus.push_back({sk.key, Full(p + h)});
    minus.push_back({sk.key, Full(p - h)});
    const std::vector<double> yp = PlainState(RifledText(plus), t), ym = PlainState(RifledText(minus), t);
    std::vector<double> d(yp.size());
    for (size_t j = 0; j < d.size(); ++j) d[j] = (yp[j] - ym[j]) / (2.0 * h);
    return d;
  };
  const std::vector<double> coarse = fd(sk.h), fine = fd(sk.h / 3.0);
  ASSERT_EQ(coarse.size(), s_end.size());
  for (const int offset : {node_offset::kPosition, node_offset::kVelocity}) {
    double scale = 0.0, worst = 0.0, steps = 0.0;
    for (size_t j = 0; j + kNodeStateSize <= s_end.size(); j += kNodeStateSize)
      for (const int k : {1, 2}) {
        const size_t i = j + static_cast<size_t>(offset + k);
        scale = std::max(scale, std::abs(fine[i]));
        worst = std::max(worst, std::abs(s_end[i] - fine[i]));
        steps = std::max(steps, std::abs(coarse[i] - fine[i]));
      }
    std::printf("%s %s: |s| %.4e, IDAS vs FD(h/3) %.3e (%.2f %%), FD(h) vs FD(h/3) %.2f %%\n", sk.key,
                offset == node_offset::kPosition ? "positions" : "velocities", scale, worst, 100.0 * worst / scale,
                100.0 * steps / scale);
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(steps, 0.005 * scale) << sk.key << ": the differences are not converged in the step";
    // The 2 %.
    EXPECT_LT(worst, 0.02 * scale) << sk.key;
  }
}

INSTANTIATE_TEST_SUITE_P(NuTiltClearance, TangentStateSensitivity,
                         ::testing::Values(StateKey{"part.projectile.material.nu", 3e-3, true},
                                           StateKey{"band.driving.tilt[1]", 1e-5, false},
                                           StateKey{"band.driving.tilt[0]", 1e-5, false},
                                           // the engraved band (interference, always in contact)
                                           StateKey{"band.driving.clearance", 1e-6, false},
                                           // The engraved band's offset (20 µm, and 0 across):
                                           // seated, so the start moves with it too. The
                                           // seating centres the band, where the law's |e| is
                                           // regularised at 1e-3 ε = 1 nm, the scale the central
                                           // difference's step moves it by: the state's
                                           // sensitivity at 1 ms is then 26 % (offset[0]) and 100 %
                                           // (offset[1], velocities) off with it, and within
                                           // 0.002 % with the exact Jacobian product, which is
                                           // checked. (At shot exit the two agree within 0.3 %:
                                           // docs/solvers.md.)
                                           StateKey{"band.driving.offset[0]", 2e-7, false, JacobianActionMethod::kJacobian},
                                           StateKey{"band.driving.offset[1]", 2e-7, false, JacobianActionMethod::kJacobian}),
                         [](const ::testing::TestParamInfo<StateKey>& param_info) {
                           std::string name = param_info.param.key;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The launch values at exit against central differences of two runs for the driving band's
// tilt about z_L (1 mrad). Difference step, from a study at rtol 1e-10 (h in rad):
//   h        d(pitch)/dθ   d(pitch rate)/dθ   d(bounce y)/dθ
//   1e-5     4.874         26184              0.198
//   3e-6     4.972         28030              0.2010
//   1e-6     5.106         29083              0.2054
// IDAS (rtol 1e-8): 4.988, 28442, 0.2015. The exit values are strongly non-linear in the
// tilt (the pitch rate is 0.92, 0.11, 0.30 and 3.15 rad/s at 0, 0.5, 1 and 1.5 mrad): at 1e-5
// the truncation shows (8 % in the pitch rate), at 1e-6 the runs' noise; 3e-6 is used.
TEST(LaunchSensitivity, BandTiltMatchesCentralDifferencesOfTwoRuns) {
  const std::string key = "band.driving.tilt[1]";
  const std::vector<CaseOverride> mesh = {{"part.projectile.elements", "12"}};
  const CaseInput input = ReadCaseInputString(RifledText(mesh), "rifled", SolverNames());
  const ShotModel model(input.spec);
  const auto sens = MakeCaseSensitivity(model, RifledText(mesh), "rifled", SolverNames(), {key}, 0.0);
  const double p = sens->Parameter(0).value;
  LaunchSensitivity launch(model, {p});
  SolveUntilExit(model, input.spec, *sens, launch);
  ASSERT_TRUE(launch.Exited());
  const double h = 3e-6;  // the study above
  std::vector<CaseOverride> plus = mesh, minus = mesh;
  for (auto* o : {&plus, &minus}) o->push_back({"solver.rtol", "1e-10"});
  plus.push_back({"band.driving.tilt", "[0.0, " + Full(p + h) + "]"});
  minus.push_back({"band.driving.tilt", "[0.0, " + Full(p - h) + "]"});
  const std::vector<double> vp = PlainExit(RifledText(plus)), vm = PlainExit(RifledText(minus));
  const auto& columns = launch.Columns();
  for (const char* name : {"pitch_rad", "pitch_rate_rad_s", "bounce_y_m"}) {
    const size_t c = static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    ASSERT_LT(c, columns.size()) << name;
    const double fd = (vp[c] - vm[c]) / (2.0 * h), exact = launch.ExitDerivatives(0)[c];
    std::printf("tilt %-18s IDAS %.6e  FD %.6e  ratio %.5f\n", name, exact, fd, exact / fd);
    EXPECT_NEAR(exact, fd, 0.02 * std::abs(fd)) << name;  // the 2 %
  }
}

}  // namespace
}  // namespace shotdyn

