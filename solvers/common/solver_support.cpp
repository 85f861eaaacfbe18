#include "solvers/common/solver_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lib/io/number_text.h"

namespace shotdyn::solver_support {

std::string MessageNumber(double value) { return FormatSignificant(value, 9); }

void ValidateCommonOptions(const SolverOptions& options) {
  if (std::string error; !options.IsValid(&error)) throw std::invalid_argument(error);
}

void ValidateProblem(const DaeSystem& system, double t0, std::span<const double> y0, std::span<const double> yp0,
                     std::span<const double> output_times) {
  const int n = system.Size();
  if (n <= 0) throw std::invalid_argument("DaeSystem::Size() = " + std::to_string(n) + ": expected > 0");
  const auto size = static_cast<size_t>(n);
  if (system.Kinds().size() != size)
    throw std::invalid_argument("DaeSystem::Kinds() has " + std::to_string(system.Kinds().size()) +
                                " entries, expected Size() = " + std::to_string(n));
  const CscPattern& pattern = system.JacobianPattern();
  if (pattern.Rows() != n || pattern.ColumnPointers().size() != size + 1 || pattern.NonZeros() <= 0)
    throw std::invalid_argument("DaeSystem::JacobianPattern() is " + std::to_string(pattern.Rows()) + " x " +
                                std::to_string(pattern.Cols()) + " with " + std::to_string(pattern.NonZeros()) +
                                " non-zeros, expected " + std::to_string(n) + " x " + std::to_string(n) +
                                " with at least one");
  if (y0.size() != size || yp0.size() != size)
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) + " values and " +
                                std::to_string(yp0.size()) + " derivatives, expected " + std::to_string(n));
  if (!std::isfinite(t0)) throw std::invalid_argument("t0 = " + MessageNumber(t0) + ": expected a finite time");
  if (output_times.empty()) throw std::invalid_argument("output_times is empty: expected at least one time > t0");
  double previous = t0;
  for (size_t i = 0; i < output_times.size(); ++i) {
    if (!(output_times[i] > previous) || !std::isfinite(output_times[i]))
      throw std::invalid_argument("output_times[" + std::to_string(i) + "] = " + MessageNumber(output_times[i]) +
                                  ": expected finite, strictly increasing times after t0 = " + MessageNumber(t0));
    previous = output_times[i];
  }
}

std::vector<double> AbsoluteTolerances(const DaeSystem& system, const SolverOptions& options,
                                       double multiplier_atol) {
  const auto& kinds = system.Kinds();
  std::vector<double> atol(kinds.size());
  for (size_t i = 0; i < kinds.size(); ++i) {
    switch (kinds[i]) {
      case ComponentKind::kPosition: atol[i] = options.atol_position_m; break;
      case ComponentKind::kVelocity: atol[i] = options.atol_velocity_m_s; break;
      case ComponentKind::kOrientation: atol[i] = options.atol_orientation; break;
      case ComponentKind::kAngularVelocity: atol[i] = options.atol_angular_velocity_rad_s; break;
      case ComponentKind::kMultiplier: atol[i] = multiplier_atol; break;
      case ComponentKind::kEnergy: atol[i] = options.atol_energy_j; break;
    }
  }
  return atol;
}

RunLimits::RunLimits(const SolverOptions& options)
    : start_(std::chrono::steady_clock::now()),
      max_wall_time_s_(options.max_wall_time_s),
      interrupt_(options.interrupt) {}

double RunLimits::ElapsedSeconds() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::optional<TerminationReason> RunLimits::Exceeded() const noexcept {
  if (interrupt_ != nullptr && interrupt_->load(std::memory_order_relaxed)) return TerminationReason::kInterrupted;
  if (max_wall_time_s_ > 0.0 && ElapsedSeconds() > max_wall_time_s_) return TerminationReason::kWallClockLimit;
  return std::nullopt;
}

std::string LimitMessage(TerminationReason reason, const SolverOptions& options, double t) {
  return (reason == TerminationReason::kWallClockLimit
              ? "stopped: the wall-clock limit of " + MessageNumber(options.max_wall_time_s) + " s was reached"
              : std::string("stopped: interrupted")) +
         " at t = " + MessageNumber(t) + " s";
}

std::string StepBudgetMessage(const SolverOptions& options, double t) {
  return "the budget of " + std::to_string(options.max_steps) + " steps was used up at t = " + MessageNumber(t) + " s";
}

std::string ObserverStopMessage(double t) { return "stopped by the observer at t = " + MessageNumber(t) + " s"; }

std::string ReachedMessage(double t) { return "reached t = " + MessageNumber(t) + " s"; }

bool IsFailure(TerminationReason reason) {
  return reason != TerminationReason::kSuccess && reason != TerminationReason::kStoppedByObserver;
}

void FinishSummary(SolverSummary& summary, TerminationReason reason, const std::string& what,
                   const std::string& details, double wall_time_s) {
  summary.reason = reason;
  summary.message = summary.solver + ": " + what + (details.empty() ? "" : " (" + details + ")");
  summary.wall_time_s = wall_time_s;
}

std::ptrdiff_t FirstNonFinite(std::span<const double> values) {
  const auto it = std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
  return it == values.end() ? -1 : it - values.begin();
}

std::string OdeFormRefusal(const DaeSystem& system, const std::string& solver) {
  const auto& kinds = system.Kinds();
  const auto algebraic = std::count(kinds.begin(), kinds.end(), ComponentKind::kMultiplier);
  const std::string instead = "use ida-klu, ida-dense or genalpha, which integrate F(t, y, y') = 0 directly";
  if (algebraic > 0)
    return "it has " + std::to_string(algebraic) + " algebraic component" + (algebraic == 1 ? "" : "s") +
           " (constraint multipliers), and " + solver + " integrates only the ODE form y' = -F(t, y, 0)/D; " + instead;
  std::vector<double> d(kinds.size(), 0.0);
  if (!system.RateDiagonal(d))
    return "its dF/dy' is not a constant diagonal D, so it has no ODE form y' = -F(t, y, 0)/D for " + solver + "; " +
           instead;
  for (size_t i = 0; i < d.size(); ++i)
    if (!(d[i] != 0.0) || !std::isfinite(d[i]))
      return "its rate diagonal D is " + MessageNumber(d[i]) + " at " + system.ComponentName(static_cast<int>(i)) +
             ", so it has no ODE form y' = -F(t, y, 0)/D for " + solver + "; " + instead;
  return {};
}

OdeForm::OdeForm(const DaeSystem& system, const std::string& solver) : system_(&system) {
  if (const std::string why = OdeFormRefusal(system, solver); !why.empty())
    throw std::invalid_argument(solver + " cannot take this system: " + why);
  const auto n = static_cast<size_t>(system.Size());
  std::vector<double> d(n);
  (void)system.RateDiagonal(d);
  inverse_rate_.resize(n);
  for (size_t i = 0; i < n; ++i) inverse_rate_[i] = 1.0 / d[i];
  zeros_.assign(n, 0.0);
  const auto rows = system.JacobianPattern().RowIndices();
  rows_.assign(rows.begin(), rows.end());
}

EvalStatus OdeForm::Rhs(double t, std::span<const double> y, std::span<double> ydot) const {
  // F = D y' + g(t, y)  ⇒  F(t, y, 0) = g  and  y' = −g / D.
  const EvalStatus status = system_->Residual(t, y, zeros_, ydot);
  if (status != EvalStatus::kOk) return status;
  for (size_t i = 0; i < ydot.size(); ++i) ydot[i] *= -inverse_rate_[i];
  return EvalStatus::kOk;
}

EvalStatus OdeForm::Jacobian(double t, std::span<const double> y, std::span<double> values) const {
  // ∂f/∂y = −D⁻¹ ∂g/∂y, and ∂g/∂y is the DAE's iteration matrix at cj = 0 on the same pattern.
  const EvalStatus status = system_->Jacobian(t, y, zeros_, 0.0, values);
  if (status != EvalStatus::kOk) return status;
  for (size_t k = 0; k < values.size(); ++k) values[k] *= -inverse_rate_[static_cast<size_t>(rows_[k])];
  return EvalStatus::kOk;
}

}  // namespace shotdyn::solver_support
