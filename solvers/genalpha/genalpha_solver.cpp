#include "solvers/genalpha/genalpha_solver.h"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {
namespace {

using solver_support::FormatDouble;
using solver_support::ScopedTimer;

// As in IdaSolver: multipliers have no common unit; a large atol keeps the Newton
// convergence test driven by the differential components.
constexpr double kMultiplierAtol = 1e6;
// Newton: at most 4 iterations per attempt (as IDA); converged when the estimated
// remaining error ss·‖δ‖ is below 0.1 in the WRMS norm of rtol / atol (IDA uses 0.33 with an
// error test behind it; a fixed step has none, so Newton is held tighter); a rate above 0.9
// is divergence.
constexpr int kMaxNewtonIterations = 4;
constexpr double kNewtonTolerance = 0.1;
constexpr double kMaxRate = 0.9;
// Converging, but no faster than a contraction of 0.3 per iteration: refactor before the next step.
constexpr double kSlowRate = 0.3;
// The remaining error is never assumed below 0.05 of the last correction, even after a fast
// contraction: a rate carried over from the previous step must not accept a first correction
// of many tolerance units (with a stale matrix on an index-2 system the rate is erratic).
constexpr double kMinRateFactor = 0.05;
// Rate assumed right after a new factorisation, before any has been measured (IDA's value).
constexpr double kFreshRateFactor = 20.0;
// Refactor when cj has moved by more than 25 % from the factored one (IDA's default
// IDASetDeltaCjLSetup); in between the correction is scaled by 2/(1 + cj/cj_factored) as IDA does.
constexpr double kRefactorCjChange = 0.25;
// A step whose Newton fails with a fresh Jacobian is retried at h/4, up to 10 times in a row.
constexpr double kCutFactor = 0.25;
constexpr int kMaxCutsInARow = 10;
// Initial multipliers and y'_0: at most 10 Newton iterations, done when the change is below 1e-3 tolerance units.
constexpr int kMaxInitialIterations = 10;
constexpr double kInitialTolerance = 1e-3;

struct Coefficients {
  double alpha_m;
  double alpha_f;
  double gamma;
};

// Jansen, Whiting & Hulbert (2000), eq. (20)–(21): second order and unconditionally stable
// for linear problems, spectral radius ρ∞ as hω → ∞.
Coefficients CoefficientsFor(double rho_infinity) {
  Coefficients c{};
  c.alpha_m = 0.5 * (3.0 - rho_infinity) / (1.0 + rho_infinity);
  c.alpha_f = 1.0 / (1.0 + rho_infinity);
  c.gamma = 0.5 + c.alpha_m - c.alpha_f;
  return c;
}

double WrmsNorm(std::span<const double> v, std::span<const double> weights, double scale) {
  double sum = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double x = scale * v[i] * weights[i];
    sum += x * x;
  }
  return std::sqrt(sum / static_cast<double>(v.size()));
}

bool AllFinite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

/// The KLU factorisation of the iteration matrix on the system's fixed pattern.
class KluSystem {
 public:
  KluSystem(const CscPattern& pattern, const sundials::Context& context, int ordering) {
    const sunindextype n = pattern.Rows();
    rhs_ = sundials::MakeSerialVector(n, context);
    solution_ = sundials::MakeSerialVector(n, context);
    // The pattern is written once: nothing here zeroes the matrix, and KLU's symbolic
    // analysis on the first factorisation is reused by every later one.
    matrix_ = sundials::MakeSparseMatrix(pattern, context);
    solver_ = sundials::MakeKluSolver(rhs_.Get(), matrix_, ordering, context);
    sundials::Check(SUNLinSolInitialize(solver_.Get()), "SUNLinSolInitialize");
    size_ = static_cast<size_t>(n);
    nnz_ = static_cast<size_t>(pattern.NonZeros());
  }

  [[nodiscard]] std::span<double> Values() { return {SUNSparseMatrix_Data(matrix_.Get()), nnz_}; }
  [[nodiscard]] std::span<double> Rhs() { return {N_VGetArrayPointer(rhs_.Get()), size_}; }
  [[nodiscard]] std::span<const double> Solution() const { return {N_VGetArrayPointer(solution_.Get()), size_}; }

  /// LU of Values(); false if KLU fails (singular matrix).
  [[nodiscard]] bool Factor() { return SUNLinSolSetup(solver_.Get(), matrix_.Get()) == SUNLS_SUCCESS; }
  /// Solution() = A⁻¹ Rhs().
  [[nodiscard]] bool Solve() {
    return SUNLinSolSolve(solver_.Get(), matrix_.Get(), solution_.Get(), rhs_.Get(), 0.0) == SUNLS_SUCCESS;
  }

 private:
  // Release order: solver, matrix, vectors (reverse of declaration).
  sundials::Vector rhs_;
  sundials::Vector solution_;
  sundials::Matrix matrix_;
  sundials::LinearSolver solver_;
  size_t size_ = 0;
  size_t nnz_ = 0;
};

// How a step attempt ended: converged; Newton failed (diverged, too slow, singular matrix);
// the residual failed recoverably (non-finite, kRecoverable: the step is cut); fatally in the
// residual or the Jacobian (the run ends).
enum class Attempt { kConverged, kNewtonFailed, kResidualRecoverable, kResidualFatal, kJacobianFatal };

}  // namespace

const std::string& GenAlphaSolver::Name() {
  static const std::string name = "genalpha";
  return name;
}

GenAlphaSolver::GenAlphaSolver(const SolverOptions& options) : options_(options) {
  solver_support::ValidateCommonOptions(options);
}

std::string GenAlphaSolver::Refusal(const DaeSystem& /*system*/) const {
  if (options_.fixed_step_s > 0.0) return {};
  return "it runs with a fixed step and has no adaptive step control yet; set [solver] fixed_step "
         "(a step in seconds, e.g. a tenth of the shortest period to resolve)";
}

SolverSummary GenAlphaSolver::Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                    std::span<const double> yp0, std::span<const double> output_times,
                                    const OutputObserver& observer) {
  const solver_support::RunLimits limits(options_);
  solver_support::ValidateProblem(system, t0, y0, yp0, output_times);
  if (const std::string why = Refusal(system); !why.empty())
    throw std::invalid_argument(Name() + " cannot take this system: " + why);

  SolverSummary summary;
  summary.solver = Name();
  summary.t_reached_s = t0;
  summary.order_last = 2;

  const CscPattern& pattern = system.JacobianPattern();
  const size_t n = static_cast<size_t>(system.Size());
  const Coefficients c = CoefficientsFor(options_.rho_infinity);
  // The largest uniform step ≤ fixed_step_s that ends exactly on the last output time.
  const double span = output_times.back() - t0;
  const double h_nominal = span / std::max(1.0, std::ceil(span / options_.fixed_step_s - 1e-9));
  const std::vector<double> atol = solver_support::AbsoluteTolerances(system, options_, kMultiplierAtol);

  std::vector<double> y(y0.begin(), y0.end()), yp(yp0.begin(), yp0.end());
  std::vector<char> algebraic(n);
  for (size_t i = 0; i < n; ++i) {
    algebraic[i] = system.IsAlgebraic(static_cast<int>(i)) ? 1 : 0;
    if (algebraic[i]) yp[i] = 0.0;
  }
  std::vector<double> y_new(n), yp_new(n), y_alpha(n), yp_alpha(n), residual(n), weights(n);
  std::string failure_detail;

  const auto finish = [&](TerminationReason reason, const std::string& what) {
    solver_support::FinishSummary(summary, reason, what,
                                  solver_support::IsFailure(reason) ? failure_detail : std::string(),
                                  limits.ElapsedSeconds());
    return summary;
  };

  sundials::Context context;
  std::unique_ptr<KluSystem> klu;
  try {
    context = sundials::MakeContext();
    klu = std::make_unique<KluSystem>(pattern, context, options_.klu_ordering);
  } catch (const sundials::SundialsError& e) {
    return finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
  }

  bool need_jacobian = true;
  double cj_factored = 0.0;
  double rate_factor = kFreshRateFactor;  // ss: estimated remaining error / last correction

  // Evaluates F into `residual`; a fatal status, an exception or a non-finite value is reported.
  const auto residual_at = [&](double t, std::span<const double> ya, std::span<const double> ypa) -> EvalStatus {
    ++summary.residual_evaluations;
    const ScopedTimer timer(summary.residual_time_s);
    EvalStatus status = EvalStatus::kFatal;
    try {
      status = system.Residual(t, ya, ypa, residual);
    } catch (const std::exception& e) {
      failure_detail = "residual threw at t = " + FormatDouble(t) + " s: " + e.what();
      return EvalStatus::kFatal;
    }
    if (status == EvalStatus::kOk && !AllFinite(residual)) {
      failure_detail = "residual produced a non-finite value at t = " + FormatDouble(t) + " s";
      return EvalStatus::kRecoverable;
    }
    if (status == EvalStatus::kFatal) failure_detail = "residual failed at t = " + FormatDouble(t) + " s";
    return status;
  };
  // J(cj) = ∂F/∂y + cj ∂F/∂y' at (t, ya, ypa), factored.
  const auto factor_at = [&](double t, std::span<const double> ya, std::span<const double> ypa,
                             double cj) -> EvalStatus {
    ++summary.jacobian_evaluations;
    EvalStatus status = EvalStatus::kFatal;
    try {
      const ScopedTimer timer(summary.jacobian_time_s);
      status = system.Jacobian(t, ya, ypa, cj, klu->Values());
    } catch (const std::exception& e) {
      failure_detail = "Jacobian threw at t = " + FormatDouble(t) + " s: " + e.what();
      return EvalStatus::kFatal;
    }
    if (status != EvalStatus::kOk) {
      if (status == EvalStatus::kFatal) failure_detail = "Jacobian failed at t = " + FormatDouble(t) + " s";
      return status;
    }
    if (!AllFinite(klu->Values())) {
      failure_detail = "Jacobian produced a non-finite value at t = " + FormatDouble(t) + " s";
      return EvalStatus::kRecoverable;
    }
    ++summary.linear_setups;
    const ScopedTimer timer(summary.factorisation_time_s);
    if (!klu->Factor()) {
      failure_detail = "KLU could not factor the iteration matrix at t = " + FormatDouble(t) + " s";
      return EvalStatus::kRecoverable;
    }
    cj_factored = cj;
    need_jacobian = false;
    rate_factor = kFreshRateFactor;
    return EvalStatus::kOk;
  };
  // δ = −J⁻¹ r into klu->Solution().
  const auto solve_correction = [&]() {
    const std::span<double> rhs = klu->Rhs();
    for (size_t i = 0; i < n; ++i) rhs[i] = -residual[i];
    const ScopedTimer timer(summary.linear_solve_time_s);
    return klu->Solve();
  };

  // Consistent initial values: y'_0 of the differential components and the multipliers,
  // y_d held, so that F(t0, y0, y'0) = 0 (IDACalcIC's IDA_YA_YDP_INIT). The Newton matrix is
  // the first step's J(cj); a change δ_d of the differential y maps to cj δ_d in y'.
  if (system.HasAlgebraic() && options_.compute_initial_conditions) {
    const double cj = c.alpha_m / (c.alpha_f * c.gamma * h_nominal);
    for (size_t i = 0; i < n; ++i) weights[i] = 1.0 / (options_.rtol * std::abs(y[i]) + atol[i]);
    bool converged = false;
    for (int iteration = 0; iteration < kMaxInitialIterations && !converged; ++iteration) {
      if (residual_at(t0, y, yp) != EvalStatus::kOk || factor_at(t0, y, yp, cj) != EvalStatus::kOk ||
          !solve_correction())
        return finish(TerminationReason::kSetupFailure,
                      "the consistent initial values could not be computed at t = " + FormatDouble(t0) + " s");
      ++summary.newton_iterations;
      const std::span<const double> delta = klu->Solution();
      double sum = 0.0;
      for (size_t i = 0; i < n; ++i) {
        if (system.IsAlgebraic(static_cast<int>(i))) {
          y[i] += delta[i];
        } else {
          yp[i] += cj * delta[i];
        }
        // In units of y: h·Δy' for the differential components.
        const double change = system.IsAlgebraic(static_cast<int>(i)) ? delta[i] : h_nominal * cj * delta[i];
        sum += (change * weights[i]) * (change * weights[i]);
      }
      converged = std::sqrt(sum / static_cast<double>(n)) <= kInitialTolerance;
    }
    if (!converged)
      return finish(TerminationReason::kSetupFailure,
                    "the consistent initial values did not converge in " + std::to_string(kMaxInitialIterations) +
                        " Newton iterations at t = " + FormatDouble(t0) + " s");
  }

  if (!observer(t0, y, yp))
    return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0));

  // One step of size h from (t, y, y'), result in (y_new, yp_new).
  const auto attempt_step = [&](double t, double h, bool& used_fresh_jacobian) -> Attempt {
    const double cj = c.alpha_m / (c.alpha_f * c.gamma * h);
    if (!need_jacobian && std::abs(cj / cj_factored - 1.0) > kRefactorCjChange) need_jacobian = true;
    used_fresh_jacobian = need_jacobian;
    const double t_alpha = t + c.alpha_f * h;
    for (size_t i = 0; i < n; ++i) {
      weights[i] = 1.0 / (options_.rtol * std::abs(y[i]) + atol[i]);
      if (algebraic[i]) {
        yp_new[i] = 0.0;  // unused: the multiplier is solved for at t_{n+α_f} directly
        y_new[i] = y[i];  // predictor: the last multiplier
      } else {
        yp_new[i] = yp[i];  // predictor: y' held, so y_{n+1} = y_n + h y'_n
        y_new[i] = y[i] + h * yp[i];
      }
    }
    double previous_norm = 0.0;
    for (int m = 0; m < kMaxNewtonIterations; ++m) {
      for (size_t i = 0; i < n; ++i) {
        y_alpha[i] = algebraic[i] ? y_new[i] : y[i] + c.alpha_f * (y_new[i] - y[i]);
        yp_alpha[i] = yp[i] + c.alpha_m * (yp_new[i] - yp[i]);
      }
      const EvalStatus status = residual_at(t_alpha, y_alpha, yp_alpha);
      if (status == EvalStatus::kFatal) return Attempt::kResidualFatal;
      if (status == EvalStatus::kRecoverable) return Attempt::kResidualRecoverable;
      if (need_jacobian) {
        const EvalStatus factored = factor_at(t_alpha, y_alpha, yp_alpha, cj);
        if (factored == EvalStatus::kFatal) return Attempt::kJacobianFatal;
        if (factored == EvalStatus::kRecoverable) return Attempt::kNewtonFailed;
      }
      if (!solve_correction()) {
        failure_detail = "KLU solve failed at t = " + FormatDouble(t_alpha) + " s";
        return Attempt::kNewtonFailed;
      }
      ++summary.newton_iterations;
      // δ is the change of y_{n+α_f}: ∂F/∂y'_{n+1} = α_f γ h J(cj), so Δy'_{n+1} = δ/(α_f γ h),
      // Δy_{n+1} = δ/α_f. A J factored at another cj is corrected as in IDA.
      const double scale = cj == cj_factored ? 1.0 : 2.0 / (1.0 + cj / cj_factored);
      const std::span<const double> delta = klu->Solution();
      for (size_t i = 0; i < n; ++i) {
        const double d = scale * delta[i];
        if (algebraic[i]) {
          y_new[i] += d;
        } else {
          yp_new[i] += d / (c.alpha_f * c.gamma * h);
          y_new[i] += d / c.alpha_f;
        }
      }
      const double norm = WrmsNorm(delta, weights, scale / c.alpha_f);
      if (m > 0) {
        // Rate of the last two corrections, not the geometric mean since the first: with
        // multipliers the first correction of a stale matrix is poor and the mean would
        // overstate the convergence (index 2: J⁻¹ has O(1/h) blocks, so an O(h)-stale J
        // contracts only by O(1)).
        const double rate = norm / previous_norm;
        if (rate > kMaxRate) return Attempt::kNewtonFailed;
        if (rate > kSlowRate) need_jacobian = true;  // converging slowly: refactor for the next step
        rate_factor = std::max(kMinRateFactor, rate / (1.0 - rate));
      }
      previous_norm = norm;
      if (rate_factor * norm <= kNewtonTolerance || norm == 0.0) return Attempt::kConverged;
    }
    return Attempt::kNewtonFailed;
  };

  // Uniform steps, and outputs interpolated between them: every change of step size costs
  // generalised-α a local error of first order (y'_n approximates y' at t_n + (γ − ½)h, an
  // offset that moves with h), so landing on each output time would ruin the second order.
  const double t_end = output_times.back();
  double t = t0;
  double h_try = h_nominal;
  // t = t_grid + k h_nominal while the steps are uniform, so that t does not drift by rounding.
  double t_grid = t0;
  long k_grid = 0;
  int cuts_in_a_row = 0;
  size_t next_output = 0;
  std::vector<double> y_out(n), yp_out(n);
  while (next_output < output_times.size()) {
    if (const auto stop = limits.Exceeded()) return finish(*stop, solver_support::LimitMessage(*stop, options_, t));
    if (summary.steps >= options_.max_steps)
      return finish(TerminationReason::kTooMuchWork, solver_support::StepBudgetMessage(options_, t));
    // Never step past the last output (models need not be defined beyond it); a step within
    // 1e-6 h of it is stretched to it.
    const bool lands = t + h_try >= t_end - 1e-6 * h_try;
    const double h = lands ? t_end - t : h_try;
    bool fresh = false;
    const Attempt result = attempt_step(t, h, fresh);
    if (result == Attempt::kResidualFatal)
      return finish(TerminationReason::kResidualFailure, "the residual failed in the step from t = " + FormatDouble(t) + " s");
    if (result == Attempt::kJacobianFatal)
      return finish(TerminationReason::kConvergenceFailures,
                    "the iteration matrix could not be set up in the step from t = " + FormatDouble(t) + " s");
    if (result == Attempt::kNewtonFailed || result == Attempt::kResidualRecoverable) {
      ++summary.convergence_failures;
      need_jacobian = true;
      // Newton failed with a Jacobian of this very step, or the residual itself failed: the
      // step is too long (a stale Jacobian is refreshed first).
      if (fresh || result == Attempt::kResidualRecoverable) {
        if (++cuts_in_a_row > kMaxCutsInARow) {
          const bool in_residual = result == Attempt::kResidualRecoverable;
          return finish(in_residual ? TerminationReason::kResidualFailure : TerminationReason::kConvergenceFailures,
                        std::string(in_residual ? "the residual" : "Newton") + " failed " +
                            std::to_string(kMaxCutsInARow + 1) + " times in a row at t = " + FormatDouble(t) +
                            " s, last step " + FormatDouble(h) + " s");
        }
        h_try = kCutFactor * h;
      }
      continue;
    }
    cuts_in_a_row = 0;
    const double t_previous = t;
    if (lands) {
      t = t_end;
    } else if (h == h_nominal) {
      t = t_grid + static_cast<double>(++k_grid) * h_nominal;
    } else {
      t += h;
      t_grid = t;
      k_grid = 0;
    }
    y.swap(y_new);  // y_new, yp_new now hold the state at t_previous
    yp.swap(yp_new);
    ++summary.steps;
    summary.step_last_s = h;
    summary.t_reached_s = t;
    h_try = std::min(h_nominal, 2.0 * h_try);  // back to the nominal step after a cut
    // Outputs in (t_previous, t]: linear interpolation, O(h²) like the method itself.
    while (next_output < output_times.size() && output_times[next_output] <= t + 1e-9 * h) {
      const double t_k = output_times[next_output];
      const double theta = std::min(1.0, (t_k - t_previous) / h);
      for (size_t i = 0; i < n; ++i) {
        y_out[i] = y_new[i] + theta * (y[i] - y_new[i]);
        yp_out[i] = yp_new[i] + theta * (yp[i] - yp_new[i]);
      }
      ++next_output;
      if (!observer(t_k, y_out, yp_out))
        return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_k));
    }
  }
  return finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary.t_reached_s));
}

}  // namespace shotdyn
