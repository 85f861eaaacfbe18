#include "solvers/genalpha/genalpha_solver.h"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {
namespace {

using solver_support::MessageNumber;
using solver_support::ScopedTimer;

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

/// One generalised-α integration of one system: the state (t, y, y'), the KLU iteration
/// matrix, the Newton state carried from step to step (whether to refactor, the factored cj,
/// the convergence-rate estimate) and the summary being filled in. Every failure becomes a
/// summary through Finish, with the detail of the last failed evaluation.
class GenAlphaRun {
 public:
  GenAlphaRun(const DaeSystem& system, const SolverOptions& options, const solver_support::RunLimits& limits,
              double t0, std::span<const double> y0, std::span<const double> yp0,
              std::span<const double> output_times)
      : system_(system),
        options_(options),
        limits_(limits),
        c_(CoefficientsFor(options.rho_infinity)),
        n_(static_cast<size_t>(system.Size())),
        t0_(t0),
        output_times_(output_times),
        atol_(solver_support::AbsoluteTolerances(system, options, options.atol_multiplier)),
        y_(y0.begin(), y0.end()),
        yp_(yp0.begin(), yp0.end()),
        algebraic_(n_),
        y_new_(n_),
        yp_new_(n_),
        y_alpha_(n_),
        yp_alpha_(n_),
        residual_(n_),
        weights_(n_) {
    summary_.solver = GenAlphaSolver::Name();
    summary_.t_reached_s = t0;
    summary_.order_last = 2;
    // The largest uniform step ≤ fixed_step_s that ends exactly on the last output time.
    const double span = output_times.back() - t0;
    h_nominal_ = span / std::max(1.0, std::ceil(span / options.fixed_step_s - 1e-9));
    for (size_t i = 0; i < n_; ++i) {
      algebraic_[i] = system.IsAlgebraic(static_cast<int>(i)) ? 1 : 0;
      if (algebraic_[i]) yp_[i] = 0.0;
    }
  }

  [[nodiscard]] SolverSummary Run(const OutputObserver& observer) {
    try {
      context_ = sundials::MakeContext();
      klu_ = std::make_unique<KluSystem>(system_.JacobianPattern(), context_, options_.klu_ordering);
    } catch (const sundials::SundialsError& e) {
      return Finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
    }
    if (system_.HasAlgebraic() && options_.compute_initial_conditions) {
      if (const auto failure = MakeInitialValuesConsistent()) return Finish(TerminationReason::kSetupFailure, *failure);
    }
    if (!observer(t0_, y_, yp_))
      return Finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0_));
    return StepThroughOutputs(observer);
  }

 private:
  SolverSummary Finish(TerminationReason reason, const std::string& what) {
    solver_support::FinishSummary(summary_, reason, what,
                                  solver_support::IsFailure(reason) ? failure_detail_ : std::string(),
                                  limits_.ElapsedSeconds());
    return summary_;
  }

  // Evaluates F into residual_; a fatal status, an exception or a non-finite value is reported.
  EvalStatus ResidualAt(double t, std::span<const double> ya, std::span<const double> ypa) {
    ++summary_.residual_evaluations;
    const ScopedTimer timer(summary_.residual_time_s);
    EvalStatus status = EvalStatus::kFatal;
    try {
      status = system_.Residual(t, ya, ypa, residual_);
    } catch (const std::exception& e) {
      failure_detail_ = "residual threw at t = " + MessageNumber(t) + " s: " + e.what();
      return EvalStatus::kFatal;
    }
    if (status == EvalStatus::kOk && !AllFinite(residual_)) {
      failure_detail_ = "residual produced a non-finite value at t = " + MessageNumber(t) + " s";
      return EvalStatus::kRecoverable;
    }
    if (status == EvalStatus::kFatal) failure_detail_ = "residual failed at t = " + MessageNumber(t) + " s";
    return status;
  }

  // J(cj) = ∂F/∂y + cj ∂F/∂y' at (t, ya, ypa), factored.
  EvalStatus FactorAt(double t, std::span<const double> ya, std::span<const double> ypa, double cj) {
    ++summary_.jacobian_evaluations;
    EvalStatus status = EvalStatus::kFatal;
    try {
      const ScopedTimer timer(summary_.jacobian_time_s);
      status = system_.Jacobian(t, ya, ypa, cj, klu_->Values());
    } catch (const std::exception& e) {
      failure_detail_ = "Jacobian threw at t = " + MessageNumber(t) + " s: " + e.what();
      return EvalStatus::kFatal;
    }
    if (status != EvalStatus::kOk) {
      if (status == EvalStatus::kFatal) failure_detail_ = "Jacobian failed at t = " + MessageNumber(t) + " s";
      return status;
    }
    if (!AllFinite(klu_->Values())) {
      failure_detail_ = "Jacobian produced a non-finite value at t = " + MessageNumber(t) + " s";
      return EvalStatus::kRecoverable;
    }
    ++summary_.linear_setups;
    const ScopedTimer timer(summary_.factorisation_time_s);
    if (!klu_->Factor()) {
      failure_detail_ = "KLU could not factor the iteration matrix at t = " + MessageNumber(t) + " s";
      return EvalStatus::kRecoverable;
    }
    cj_factored_ = cj;
    need_jacobian_ = false;
    rate_factor_ = kFreshRateFactor;
    return EvalStatus::kOk;
  }

  // δ = −J⁻¹ r into klu_->Solution().
  bool SolveCorrection() {
    const std::span<double> rhs = klu_->Rhs();
    for (size_t i = 0; i < n_; ++i) rhs[i] = -residual_[i];
    const ScopedTimer timer(summary_.linear_solve_time_s);
    return klu_->Solve();
  }

  // Consistent initial values: y'_0 of the differential components and the multipliers,
  // y_d held, so that F(t0, y0, y'0) = 0 (IDACalcIC's IDA_YA_YDP_INIT). The Newton matrix is
  // the first step's J(cj); a change δ_d of the differential y maps to cj δ_d in y'.
  // Returns why it failed, nothing on success.
  std::optional<std::string> MakeInitialValuesConsistent() {
    const double cj = c_.alpha_m / (c_.alpha_f * c_.gamma * h_nominal_);
    for (size_t i = 0; i < n_; ++i) weights_[i] = 1.0 / (options_.rtol * std::abs(y_[i]) + atol_[i]);
    bool converged = false;
    for (int iteration = 0; iteration < kMaxInitialIterations && !converged; ++iteration) {
      if (ResidualAt(t0_, y_, yp_) != EvalStatus::kOk || FactorAt(t0_, y_, yp_, cj) != EvalStatus::kOk ||
          !SolveCorrection())
        return "the consistent initial values could not be computed at t = " + MessageNumber(t0_) + " s";
      ++summary_.newton_iterations;
      const std::span<const double> delta = klu_->Solution();
      double sum = 0.0;
      for (size_t i = 0; i < n_; ++i) {
        if (system_.IsAlgebraic(static_cast<int>(i))) {
          y_[i] += delta[i];
        } else {
          yp_[i] += cj * delta[i];
        }
        // In units of y: h·Δy' for the differential components.
        const double change = system_.IsAlgebraic(static_cast<int>(i)) ? delta[i] : h_nominal_ * cj * delta[i];
        sum += (change * weights_[i]) * (change * weights_[i]);
      }
      converged = std::sqrt(sum / static_cast<double>(n_)) <= kInitialTolerance;
    }
    if (!converged)
      return "the consistent initial values did not converge in " + std::to_string(kMaxInitialIterations) +
             " Newton iterations at t = " + MessageNumber(t0_) + " s";
    return std::nullopt;
  }

  // One step of size h from (t, y, y'), result in (y_new_, yp_new_).
  Attempt AttemptStep(double t, double h, bool& used_fresh_jacobian) {
    const double cj = c_.alpha_m / (c_.alpha_f * c_.gamma * h);
    if (!need_jacobian_ && std::abs(cj / cj_factored_ - 1.0) > kRefactorCjChange) need_jacobian_ = true;
    used_fresh_jacobian = need_jacobian_;
    const double t_alpha = t + c_.alpha_f * h;
    for (size_t i = 0; i < n_; ++i) {
      weights_[i] = 1.0 / (options_.rtol * std::abs(y_[i]) + atol_[i]);
      if (algebraic_[i]) {
        yp_new_[i] = 0.0;  // unused: the multiplier is solved for at t_{n+α_f} directly
        y_new_[i] = y_[i];  // predictor: the last multiplier
      } else {
        yp_new_[i] = yp_[i];  // predictor: y' held, so y_{n+1} = y_n + h y'_n
        y_new_[i] = y_[i] + h * yp_[i];
      }
    }
    double previous_norm = 0.0;
    for (int m = 0; m < kMaxNewtonIterations; ++m) {
      for (size_t i = 0; i < n_; ++i) {
        y_alpha_[i] = algebraic_[i] ? y_new_[i] : y_[i] + c_.alpha_f * (y_new_[i] - y_[i]);
        yp_alpha_[i] = yp_[i] + c_.alpha_m * (yp_new_[i] - yp_[i]);
      }
      const EvalStatus status = ResidualAt(t_alpha, y_alpha_, yp_alpha_);
      if (status == EvalStatus::kFatal) return Attempt::kResidualFatal;
      if (status == EvalStatus::kRecoverable) return Attempt::kResidualRecoverable;
      if (need_jacobian_) {
        const EvalStatus factored = FactorAt(t_alpha, y_alpha_, yp_alpha_, cj);
        if (factored == EvalStatus::kFatal) return Attempt::kJacobianFatal;
        if (factored == EvalStatus::kRecoverable) return Attempt::kNewtonFailed;
      }
      if (!SolveCorrection()) {
        failure_detail_ = "KLU solve failed at t = " + MessageNumber(t_alpha) + " s";
        return Attempt::kNewtonFailed;
      }
      ++summary_.newton_iterations;
      // δ is the change of y_{n+α_f}: ∂F/∂y'_{n+1} = α_f γ h J(cj), so Δy'_{n+1} = δ/(α_f γ h),
      // Δy_{n+1} = δ/α_f. A J factored at another cj is corrected as in IDA.
      const double scale = cj == cj_factored_ ? 1.0 : 2.0 / (1.0 + cj / cj_factored_);
      const std::span<const double> delta = klu_->Solution();
      for (size_t i = 0; i < n_; ++i) {
        const double d = scale * delta[i];
        if (algebraic_[i]) {
          y_new_[i] += d;
        } else {
          yp_new_[i] += d / (c_.alpha_f * c_.gamma * h);
          y_new_[i] += d / c_.alpha_f;
        }
      }
      const double norm = WrmsNorm(delta, weights_, scale / c_.alpha_f);
      if (m > 0) {
        // Rate of the last two corrections, not the geometric mean since the first: with
        // multipliers the first correction of a stale matrix is poor and the mean would
        // overstate the convergence (index 2: J⁻¹ has O(1/h) blocks, so an O(h)-stale J
        // contracts only by O(1)).
        const double rate = norm / previous_norm;
        if (rate > kMaxRate) return Attempt::kNewtonFailed;
        if (rate > kSlowRate) need_jacobian_ = true;  // converging slowly: refactor for the next step
        rate_factor_ = std::max(kMinRateFactor, rate / (1.0 - rate));
      }
      previous_norm = norm;
      if (rate_factor_ * norm <= kNewtonTolerance || norm == 0.0) return Attempt::kConverged;
    }
    return Attempt::kNewtonFailed;
  }

  // Uniform steps, and outputs interpolated between them: every change of step size costs
  // generalised-α a local error of first order (y'_n approximates y' at t_n + (γ − ½)h, an
  // offset that moves with h), so landing on each output time would ruin the second order.
  SolverSummary StepThroughOutputs(const OutputObserver& observer) {
    const double t_end = output_times_.back();
    double t = t0_;
    double h_try = h_nominal_;
    // t = t_grid + k h_nominal while the steps are uniform, so that t does not drift by rounding.
    double t_grid = t0_;
    long k_grid = 0;
    int cuts_in_a_row = 0;
    size_t next_output = 0;
    std::vector<double> y_out(n_), yp_out(n_);
    while (next_output < output_times_.size()) {
      if (const auto stop = limits_.Exceeded()) return Finish(*stop, solver_support::LimitMessage(*stop, options_, t));
      if (summary_.steps >= options_.max_steps)
        return Finish(TerminationReason::kTooMuchWork, solver_support::StepBudgetMessage(options_, t));
      // Never step past the last output (models need not be defined beyond it); a step within
      // 1e-6 h of it is stretched to it.
      const bool lands = t + h_try >= t_end - 1e-6 * h_try;
      const double h = lands ? t_end - t : h_try;
      bool fresh = false;
      const Attempt result = AttemptStep(t, h, fresh);
      if (result == Attempt::kResidualFatal)
        return Finish(TerminationReason::kResidualFailure,
                      "the residual failed in the step from t = " + MessageNumber(t) + " s");
      if (result == Attempt::kJacobianFatal)
        return Finish(TerminationReason::kConvergenceFailures,
                      "the iteration matrix could not be set up in the step from t = " + MessageNumber(t) + " s");
      if (result == Attempt::kNewtonFailed || result == Attempt::kResidualRecoverable) {
        ++summary_.convergence_failures;
        need_jacobian_ = true;
        // Newton failed with a Jacobian of this very step, or the residual itself failed: the
        // step is too long (a stale Jacobian is refreshed first).
        if (fresh || result == Attempt::kResidualRecoverable) {
          if (++cuts_in_a_row > kMaxCutsInARow) {
            const bool in_residual = result == Attempt::kResidualRecoverable;
            return Finish(in_residual ? TerminationReason::kResidualFailure : TerminationReason::kConvergenceFailures,
                          std::string(in_residual ? "the residual" : "Newton") + " failed " +
                              std::to_string(kMaxCutsInARow + 1) + " times in a row at t = " + MessageNumber(t) +
                              " s, last step " + MessageNumber(h) + " s");
          }
          h_try = kCutFactor * h;
        }
        continue;
      }
      cuts_in_a_row = 0;
      const double t_previous = t;
      if (lands) {
        t = t_end;
      } else if (h == h_nominal_) {
        t = t_grid + static_cast<double>(++k_grid) * h_nominal_;
      } else {
        t += h;
        t_grid = t;
        k_grid = 0;
      }
      y_.swap(y_new_);  // y_new_, yp_new_ now hold the state at t_previous
      yp_.swap(yp_new_);
      ++summary_.steps;
      summary_.step_last_s = h;
      summary_.t_reached_s = t;
      h_try = std::min(h_nominal_, 2.0 * h_try);  // back to the nominal step after a cut
      // Outputs in (t_previous, t]: linear interpolation, O(h²) like the method itself.
      while (next_output < output_times_.size() && output_times_[next_output] <= t + 1e-9 * h) {
        const double t_k = output_times_[next_output];
        const double theta = std::min(1.0, (t_k - t_previous) / h);
        for (size_t i = 0; i < n_; ++i) {
          y_out[i] = y_new_[i] + theta * (y_[i] - y_new_[i]);
          yp_out[i] = yp_new_[i] + theta * (yp_[i] - yp_new_[i]);
        }
        ++next_output;
        if (!observer(t_k, y_out, yp_out))
          return Finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_k));
      }
    }
    return Finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary_.t_reached_s));
  }

  const DaeSystem& system_;
  const SolverOptions& options_;
  const solver_support::RunLimits& limits_;
  const Coefficients c_;
  const size_t n_;
  const double t0_;
  const std::span<const double> output_times_;
  double h_nominal_ = 0.0;
  const std::vector<double> atol_;
  std::vector<double> y_, yp_;
  std::vector<char> algebraic_;
  std::vector<double> y_new_, yp_new_, y_alpha_, yp_alpha_, residual_, weights_;
  SolverSummary summary_;
  std::string failure_detail_;  ///< what the last failed evaluation reported
  // Release order: the KLU system before its context.
  sundials::Context context_;
  std::unique_ptr<KluSystem> klu_;
  bool need_jacobian_ = true;
  double cj_factored_ = 0.0;
  double rate_factor_ = kFreshRateFactor;  ///< ss: estimated remaining error / last correction
};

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
  GenAlphaRun run(system, options_, limits, t0, y0, yp0, output_times);
  return run.Run(observer);
}

}  // namespace shotdyn
