// Solvers that agree (issue 11, item 5): every solver fires the default APFSDS round
// (cases/apfsds_120mm.toml, the built-in default) at the case's tolerances and at tighter
// ones, and every launch parameter at shot exit is compared.
//
// All solvers integrate the same semi-discrete model, so they may differ only by their
// time-integration error. Each solver runs at three levels: the case's [solver] tolerances,
// rtol / 10 and rtol / 100 with every atol scaled alike (genalpha, which has a fixed step:
// h = 2e-6 s, h/2, h/4), and its error at level L is estimated from its own runs,
//   ε_L = |v(L) − v(L + 1)|.
// Checks, on every launch parameter at exit:
//   1. ε_1 ≤ 2 % of the parameter's scale: at a tenth of the case's tolerance the tolerance
//      error is inside the GCI target of issue 11 item 3;
//   2. any two solvers agree within their error estimates at every level;
//   3. at the case's tolerance (what `shotdyn run` uses) every solver is within the GCI
//      target of the converged answer, or within twice the default solver's own error there;
//   4. independently of any solver's error estimate, every run keeps the round's
//      angular-momentum balance about the bore axis, H_x(t) − H_x(0) = ∫ τ_x dt, with τ_x
//      the moment about x_G of every load (bands, pressure, gravity, interface).
// Check 3 fails for arkode-dopri5 with SUNDIALS' WRMS error norm (spin +0.57 rad/s against
// +0.018; solvers/arkode/arkode_solver.cpp, WeightedMaxNorm).
//
// ida-dense is left out: it is IDA with a dense LU instead of KLU (the same integrator, the
// same steps to round-off), and on this round of 702 unknowns it costs ~14 s a run.

#include <algorithm>
#include <array>
#include <functional>
#include <stdexcept>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/io/case_reader.h"
#include "lib/sparse/csc_pattern.h"
#include "lib/math/rotation.h"
#include "models/output/recorder.h"
#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

// GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address; clang reports it through
// __has_feature (as tests/soak/soak_test.cpp).
#if defined(__SANITIZE_ADDRESS__)
#define SHOTDYN_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHOTDYN_UNDER_ASAN 1
#endif
#endif

namespace shotdyn {
namespace {

// genalpha's coarsest step [s]: about the step IDA takes on this round (1e-6 .. 2e-6 s).
constexpr double kGenalphaStep_s = 2e-6;

/// One launch parameter at exit.
struct Parameter {
  const char* name;
  double LaunchState::*value;
};

const std::vector<Parameter> kParameters = {
    {"exit time", &LaunchState::t_s},
    {"axial velocity", &LaunchState::axial_velocity_m_s},
    {"pitch", &LaunchState::pitch_rad},
    {"yaw", &LaunchState::yaw_rad},
    {"pitch rate", &LaunchState::pitch_rate_rad_s},
    {"yaw rate", &LaunchState::yaw_rate_rad_s},
    {"spin rate", &LaunchState::spin_rate_rad_s},
    {"bounce y", &LaunchState::bounce_y_m},
    {"bounce z", &LaunchState::bounce_z_m},
    {"bounce velocity y", &LaunchState::bounce_velocity_y_m_s},
    {"bounce velocity z", &LaunchState::bounce_velocity_z_m_s},
};

/// Moment about x_G of every load at state y: Σ (p × f_G + R_GL m_L)_x over the loads' nodes.
double LoadTorqueX(const ShotModel& model, double t, std::span<const double> y) {
  double torque = 0.0;
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  std::array<NodeWrench<double>, kMaxLoadNodes> w;
  for (size_t i = 0; i < model.LoadCount(); ++i) {
    const Load& load = model.LoadAt(i);
    const size_t n = load.Nodes().size();
    model.GatherLoadState(load, y, std::span(x.data(), n));
    std::fill(w.begin(), w.end(), NodeWrench<double>{});
    load.Evaluate(t, std::span<const NodeKinematics<double>>(x.data(), n), std::span(w.data(), n));
    for (size_t k = 0; k < n; ++k)
      torque += x[k].p_GN_G.cross(w[k].f_G)(0) + (QuatToMatrix<double>(x[k].q_GL) * w[k].m_L)(0);
  }
  return torque;
}

/// The round plus one state, the loads' torque impulse about x_G, Q' = τ_x(t, y), Q(0) = 0,
/// integrated by the solver under test along with the round. Sampling τ_x at the outputs
/// instead would not do: it is a stiff function of the band nodes' spin (the regularised
/// friction, ∂τ/∂ω ≈ μ N r² / v_slip ≈ 40 N m s), and an explicit method's states at the ends
/// of its steps carry spin errors within tolerance that this turns into torque errors of
/// ±0.1 N m, while its stages integrate the torque consistently. The row of Q in the
/// Jacobian holds only its diagonal (∂τ/∂y is left out): Q does not feed back into the
/// round, so Newton still converges, Q one iteration behind.
class WithTorqueImpulse final : public DaeSystem {
 public:
  explicit WithTorqueImpulse(const ShotModel& model) : model_(model), n_(static_cast<size_t>(model.Size())) {
    kinds_ = model.Kinds();
    // Q must not steer the step: a tight tolerance on it would make the error control watch
    // the stiff torque and hide what the round's own tolerances let through (it did: with
    // Q at the position tolerance the WRMS-norm arkode-dopri5 gave the right spin). The
    // angular-velocity tolerance (≥ 1e-4 here) is ~100 times Q's whole value (~5e-5 N m s),
    // so Q never limits a step; it is integrated with the stages the round's steps use.
    kinds_.push_back(ComponentKind::kAngularVelocity);
    const CscPattern& p = model.JacobianPattern();
    PatternBuilder builder(static_cast<CscPattern::Index>(n_ + 1));
    for (size_t col = 0; col < n_; ++col)
      for (auto k = p.ColumnPointers()[col]; k < p.ColumnPointers()[col + 1]; ++k)
        builder.Add(p.RowIndices()[static_cast<size_t>(k)], static_cast<CscPattern::Index>(col));
    const auto q = static_cast<CscPattern::Index>(n_);
    builder.Add(q, q);
    pattern_ = builder.Build();
    // Columns 0..n−1 are the model's, column n holds (n, n) alone: the model's values
    // come first, in its order, and Q's diagonal last.
    model_nonzeros_ = static_cast<size_t>(p.NonZeros());
    if (pattern_.NonZeros() != p.NonZeros() + 1) throw std::logic_error("unexpected pattern");
  }
  [[nodiscard]] int Size() const override { return static_cast<int>(n_ + 1); }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return kinds_; }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return pattern_; }
  void InitialState(double t0, std::span<double> y0, std::span<double> yp0) const override {
    model_.InitialState(t0, y0.first(n_), yp0.first(n_));
    y0[n_] = 0.0;
    yp0[n_] = LoadTorqueX(model_, t0, y0.first(n_));
  }
  bool RateDiagonal(std::span<double> d) const override {
    if (!model_.RateDiagonal(d.first(n_))) return false;
    d[n_] = 1.0;
    return true;
  }

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override {
    const EvalStatus status = model_.Residual(t, y.first(n_), yp.first(n_), r.first(n_));
    r[n_] = yp[n_] - LoadTorqueX(model_, t, y.first(n_));
    return status;
  }
  EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values) const override {
    const EvalStatus status = model_.Jacobian(t, y.first(n_), yp.first(n_), cj, values.first(model_nonzeros_));
    values[model_nonzeros_] = cj;
    return status;
  }

 private:
  const ShotModel& model_;
  size_t n_;
  size_t model_nonzeros_ = 0;
  std::vector<ComponentKind> kinds_;
  CscPattern pattern_;
};

struct Firing {
  bool ok = false;
  std::string message;
  long steps = 0;
  LaunchState exit;
  double max_imbalance = 0.0;  ///< max over the outputs up to exit of |H_x(t) − H_x(0) − Q(t)| [kg m²/s]
};

Firing Fire(const CaseSpec& spec, const std::string& solver_name, const SolverOptions& options) {
  const ShotModel model(spec);
  const WithTorqueImpulse system(model);
  const size_t n = static_cast<size_t>(model.Size());
  RecorderOptions ro;  // in memory only
  ro.stop_at_shot_exit = true;
  Recorder recorder(model, ro);
  std::vector<double> y0(n + 1), yp0(n + 1);
  system.InitialState(0.0, y0, yp0);
  // The case's outputs (every 2e-5 s), as `shotdyn run` has them.
  const double dt = spec.output.interval_s > 0 ? spec.output.interval_s : spec.run.t_end_s / 1000.0;
  std::vector<double> times;
  for (long i = 1; static_cast<double>(i) * dt <= spec.run.t_end_s * (1 + 1e-12); ++i)
    times.push_back(static_cast<double>(i) * dt);
  const double h_x0 = ComputeInvariants(model, std::span<const double>(y0).first(n)).angular_momentum_G(0);
  Firing f;
  auto solver = CreateSolver(solver_name, options);
  const SolverSummary summary =
      solver->Solve(system, 0.0, y0, yp0, times, [&](double t, std::span<const double> y, std::span<const double> yp) {
        recorder.Observe(t, y.first(n), yp.first(n));
        if (!recorder.Results().shot_exited) {
          const double h_x = ComputeInvariants(model, y.first(n)).angular_momentum_G(0);
          f.max_imbalance = std::max(f.max_imbalance, std::abs(h_x - h_x0 - y[n]));
        }
        return !recorder.Done();
      });
  recorder.Close();
  f.message = summary.message;
  f.steps = summary.steps;
  const RunResults& r = recorder.Results();
  f.ok = r.shot_exited && (summary.Succeeded() || summary.reason == TerminationReason::kStoppedByObserver);
  f.exit = r.at_exit;
  return f;
}

/// One solver at three tolerances: the case's, / 10 and / 100 (genalpha: h, h/2, h/4).
struct SolverRuns {
  std::string solver;
  std::array<Firing, 3> level;
};

TEST(SolverAgreement, EverySolverGivesTheSameLaunchParametersOnTheDefaultRound) {
#if defined(SHOTDYN_UNDER_ASAN)
  // Twelve firings of the full round: ~30 s of CPU in a Release build, far too long under
  // ASan at -O1. tests/solvers and the program tests cover the solvers' code under ASan.
  GTEST_SKIP() << "twelve full firings are too slow under AddressSanitizer";
#endif
  // The default round on a coarse mesh (40 + 12) at rtol 1e-5: every solver integrates the
  // same semi-discrete problem, so agreement needs no converged mesh, and the shipped
  // converged one (320 + 96, rtol 1e-7) would make the explicit solver's twelve firings
  // minutes long.
  const CaseSpec spec = ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/apfsds_120mm.toml", SolverNames(),
                                     {{"part.penetrator.elements", "40"}, {"part.sabot.elements", "12"},
                                      {"solver.rtol", "1e-5"}});
  const std::vector<std::string> names = {"ida-klu", "cvode-klu", "arkode-dopri5", "genalpha"};
  auto options = [&](const std::string& name, int level) {
    const double factor = std::pow(10.0, -level);
    if (name != "genalpha") return WithRtol(spec.solver, spec.solver.rtol * factor);
    SolverOptions o = spec.solver;
    o.fixed_step_s = kGenalphaStep_s / std::pow(2.0, level);
    return o;
  };
  // The runs share nothing (each builds its own model and solver): two at a time on the
  // machine's two cores.
  std::vector<std::function<Firing()>> jobs;
  for (const std::string& name : names)
    for (int level = 0; level < 3; ++level)
      jobs.emplace_back([&spec, name, o = options(name, level)] { return Fire(spec, name, o); });
  std::vector<Firing> done(jobs.size());
  for (size_t i = 0; i < jobs.size(); i += 2) {
    auto other = std::async(std::launch::async, jobs[i]);
    if (i + 1 < jobs.size()) done[i + 1] = jobs[i + 1]();
    done[i] = other.get();
  }
  std::vector<SolverRuns> runs;
  for (size_t k = 0; k < names.size(); ++k) {
    runs.push_back({names[k], {done[3 * k], done[3 * k + 1], done[3 * k + 2]}});
    for (int level = 0; level < 3; ++level)
      ASSERT_TRUE(runs.back().level[level].ok) << names[k] << " at level " << level << ": " << runs.back().level[level].message;
  }

  // Scales, from ida-klu's tightest run (any solver's would do: they agree to far better
  // than these are used for). A near-zero parameter is measured against its family's largest
  // member, as issue 11 item 3 asks: the transverse rates against the larger of the two
  // (the spin too: on a smooth-bore round it is near zero and matters through its gyroscopic
  // coupling to them), the angles, offsets and their rates likewise.
  const LaunchState& ref = runs.front().level[2].exit;
  const double rate_scale = std::max(std::abs(ref.pitch_rate_rad_s), std::abs(ref.yaw_rate_rad_s));
  const double angle_scale = std::max(std::abs(ref.pitch_rad), std::abs(ref.yaw_rad));
  const double offset_scale = std::max(std::abs(ref.bounce_y_m), std::abs(ref.bounce_z_m));
  const double bounce_rate_scale = std::max(std::abs(ref.bounce_velocity_y_m_s), std::abs(ref.bounce_velocity_z_m_s));
  const std::map<std::string, double> scale = {
      {"exit time", ref.t_s},          {"axial velocity", ref.axial_velocity_m_s},
      {"pitch", angle_scale},          {"yaw", angle_scale},
      {"pitch rate", rate_scale},      {"yaw rate", rate_scale},
      {"spin rate", std::max(std::abs(ref.spin_rate_rad_s), rate_scale)},
      {"bounce y", offset_scale},      {"bounce z", offset_scale},
      {"bounce velocity y", bounce_rate_scale}, {"bounce velocity z", bounce_rate_scale},
  };
  // The GCI target of issue 11 item 3: a converged mesh's launch values are known to 2 % of
  // their scale, so a solver's tolerance error must stay inside that.
  constexpr double kTarget = 0.02;
  // Floor of the agreement bands, 20 times below the target: it covers only two runs of one
  // solver agreeing by chance far better than their tolerance (ε ≈ 0), and the linear
  // interpolation of the launch values between the outputs around exit, which differs
  // between solvers by O(Δt_exit · dv/dt), ≪ 1e-3 of every scale here.
  constexpr double kFloor = 1e-3;

  // ε_L = |v(level L) − v(level L+1)|: about the error of level L (see 2. below).
  auto eps = [](const SolverRuns& s, int level, const Parameter& p) {
    return std::abs(s.level[level].exit.*p.value - s.level[level + 1].exit.*p.value);
  };
  for (const SolverRuns& s : runs) {
    std::printf("%-14s steps %6ld / %6ld / %6ld\n", s.solver.c_str(), s.level[0].steps, s.level[1].steps,
                s.level[2].steps);
    for (const Parameter& p : kParameters)
      std::printf("  %-18s %+.7e %+.7e %+.7e  eps0 %.1e eps1 %.1e of scale\n", p.name, s.level[0].exit.*p.value,
                  s.level[1].exit.*p.value, s.level[2].exit.*p.value, eps(s, 0, p) / scale.at(p.name),
                  eps(s, 1, p) / scale.at(p.name));
  }

  for (const Parameter& p : kParameters) {
    const double sc = scale.at(p.name);
    ASSERT_GT(sc, 0.0) << p.name;
    for (const SolverRuns& a : runs) {
      // 1. At a tenth of the case's tolerance every solver's error is inside the target.
      //    (At the case's own it is not for ida-klu's and cvode-klu's bounce velocities, whose
      //    ε_0 reaches 2-4 % of scale: rtol 1e-5 is looser than issue 11 item 4 asks.)
      EXPECT_LE(eps(a, 1, p), kTarget * sc) << a.solver << ": " << p.name << " changes by " << eps(a, 1, p)
                                            << " from rtol/10 to rtol/100, over " << kTarget << " of scale " << sc;
      for (const SolverRuns& b : runs) {
        if (&b <= &a) continue;
        for (int level = 0; level < 3; ++level) {
          // 2. Two solvers agree within their error estimates. At levels 0 and 1 each run is
          //    off by e_L = ε_L r/(r − 1), r = e_L / e_(L+1) the error's ratio per level:
          //    ≈ 1.1 ε_L for tolerance-proportional BDF and RK (r ≈ 10), ≈ 1.7 ε_L for
          //    genalpha, whose observed r per halving of h is 2.2-2.4 on this round and the
          //    rifled one (order ≈ 1.2, not its nominal 2). The factor 2 covers both. At level 2 each run is off by at most ε_1 whenever level 1's
          //    error is at least twice level 2's (|e_1 − e_2| ≥ |e_2|).
          const int e_level = std::min(level, 1);
          const double band = (level < 2 ? 2.0 : 1.0) * (eps(a, e_level, p) + eps(b, e_level, p)) + kFloor * sc;
          const double va = a.level[level].exit.*p.value, vb = b.level[level].exit.*p.value;
          EXPECT_LE(std::abs(va - vb), band) << p.name << " at level " << level << ": " << a.solver << " " << va
                                             << " vs " << b.solver << " " << vb << ", errors estimated at "
                                             << eps(a, e_level, p) << " and " << eps(b, e_level, p);
        }
      }
    }
  }

  // 3. At the case's own tolerance, what `shotdyn run` uses: no solver is further from the
  //    converged answer v* (ida-klu at a hundredth of the tolerance, within ε_1 of every
  //    solver's by 2.) than the GCI target, or than twice ida-klu's own error there where
  //    the case's tolerance costs ida-klu more than that (its bounce velocities: 2-4 % of
  //    scale). The pairwise bands of 2. at this level are
  //    each solver's own ε_0 and so cannot catch a solver that is far off and does not
  //    notice (arkode-dopri5 in the WRMS norm: spin +0.57 rad/s here, ε_0 = 0.55 rad/s).
  const SolverRuns& ida = runs.front();
  for (const Parameter& p : kParameters) {
    const double sc = scale.at(p.name);
    const double v_star = ida.level[2].exit.*p.value;
    const double ida_error = std::abs(ida.level[0].exit.*p.value - v_star);
    const double band = std::max(kTarget * sc, 2.0 * ida_error) + kFloor * sc;
    for (const SolverRuns& s : runs) {
      const double v = s.level[0].exit.*p.value;
      EXPECT_LE(std::abs(v - v_star), band) << s.solver << " at the case's tolerance: " << p.name << " " << v
                                            << ", converged " << v_star << " (ida-klu is off by " << ida_error << ")";
    }
  }

  // 4. The angular-momentum balance about x_G, in the spin rate an imbalance ΔH would make
  //    (ΔH / I_xx), held to the spin error accepted in 1. It holds for every solver, and
  //    held for the WRMS-norm arkode-dopri5 too (to 3e-9 rad/s): the spurious spin came
  //    from the loads' torque on the rattling band node, not from a failure to integrate it.
  const double polar_inertia = ShotModel(spec).PolarInertia_kg_m2();
  const double spin_band = kTarget * scale.at("spin rate");
  for (const SolverRuns& s : runs)
    for (int level = 0; level < 3; ++level) {
      const double imbalance = s.level[level].max_imbalance / polar_inertia;
      std::printf("%-14s level %d: max |H_x - H_x(0) - Q| / I_xx = %.3e rad/s\n", s.solver.c_str(), level, imbalance);
      EXPECT_LE(imbalance, spin_band) << s.solver << " at level " << level
                                      << ": the solution's H_x departs from the loads' torque impulse by "
                                      << imbalance << " rad/s in spin";
    }
}

}  // namespace
}  // namespace shotdyn
