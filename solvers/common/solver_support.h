#pragma once
// Pieces every integrator in solvers/ shares: option and input validation, per-kind
// absolute tolerances, the wall-clock / interrupt check, timers, the summary's closing
// message, and the ODE form
//
//   y' = f(t, y) = −F(t, y, 0) / D,   ∂f/∂y = −D⁻¹ ∂F/∂y,
//
// of a DaeSystem with a constant rate diagonal D = ∂F/∂y' and no algebraic components.
// Private to solvers/ (no SUNDIALS types here, so it could be public, but nothing outside needs it).

#include <chrono>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/solve/solver.h"

namespace shotdyn::solver_support {

/// A value as the solvers' messages quote it, for people: 9 significant digits
/// (FormatSignificant; lib/io's FormatDouble is the round-trip form the output files use).
[[nodiscard]] std::string MessageNumber(double value);

/// Throws std::invalid_argument with SolverOptions::IsValid's message unless the options are valid.
void ValidateCommonOptions(const SolverOptions& options);

/// Throws std::invalid_argument on inconsistent sizes or output times that are empty,
/// not strictly increasing or not after t0.
void ValidateProblem(const DaeSystem& system, double t0, std::span<const double> y0, std::span<const double> yp0,
                     std::span<const double> output_times);

/// atol of every component from its kind; `multiplier_atol` for the algebraic ones.
[[nodiscard]] std::vector<double> AbsoluteTolerances(const DaeSystem& system, const SolverOptions& options,
                                                     double multiplier_atol);

/// The wall-clock budget and interrupt flag of SolverOptions, the one stop check of every
/// solver: polled once per internal step (genalpha, the ODE forms) or at every residual
/// evaluation (IDA, from its C callback: hence noexcept). The budget runs from construction.
class RunLimits {
 public:
  explicit RunLimits(const SolverOptions& options);
  /// kInterrupted or kWallClockLimit once one applies (the interrupt first), nothing otherwise.
  [[nodiscard]] std::optional<TerminationReason> Exceeded() const noexcept;
  [[nodiscard]] double ElapsedSeconds() const noexcept;

 private:
  std::chrono::steady_clock::time_point start_;
  double max_wall_time_s_;
  const std::atomic<bool>* interrupt_;
};

/// Message of a stop for `reason` (wall clock, interrupt) at time t: "stopped: the wall-clock
/// limit of … s was reached at t = … s" or "stopped: interrupted at t = … s".
[[nodiscard]] std::string LimitMessage(TerminationReason reason, const SolverOptions& options, double t);

/// "the budget of N steps was used up at t = ... s" (SolverOptions::max_steps spent).
[[nodiscard]] std::string StepBudgetMessage(const SolverOptions& options, double t);
/// "stopped by the observer at t = ... s".
[[nodiscard]] std::string ObserverStopMessage(double t);
/// "reached t = ... s".
[[nodiscard]] std::string ReachedMessage(double t);

/// True unless the run succeeded or its observer stopped it: the reasons after which a
/// solver appends what it knows of the trouble to the summary's message.
[[nodiscard]] bool IsFailure(TerminationReason reason);

/// Closes `summary` (its `solver` already set): reason, message "<solver>: <what>", followed
/// by " (<details>)" when `details` is not empty, and the wall time.
void FinishSummary(SolverSummary& summary, TerminationReason reason, const std::string& what,
                   const std::string& details, double wall_time_s);

/// Adds the time from its construction to its destruction to `total` [s].
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

/// Index of the first NaN or Inf in `values`, −1 when all are finite.
[[nodiscard]] std::ptrdiff_t FirstNonFinite(std::span<const double> values);

/// Why an ODE-form integrator named `solver` cannot take `system`; empty when it can.
[[nodiscard]] std::string OdeFormRefusal(const DaeSystem& system, const std::string& solver);

/// The ODE form of a DaeSystem for which OdeFormRefusal is empty. Holds scratch space,
/// so the evaluations do not allocate; one instance per run.
class OdeForm {
 public:
  /// Throws std::invalid_argument if OdeFormRefusal(system, solver) is not empty.
  OdeForm(const DaeSystem& system, const std::string& solver);

  [[nodiscard]] int Size() const { return static_cast<int>(inverse_rate_.size()); }
  [[nodiscard]] const CscPattern& Pattern() const { return system_->JacobianPattern(); }

  /// ydot = −F(t, y, 0) / D.
  [[nodiscard]] EvalStatus Rhs(double t, std::span<const double> y, std::span<double> ydot) const;
  /// values = −D⁻¹ (∂F/∂y)(t, y, 0) on the system's pattern (J with cj = 0, rows scaled).
  [[nodiscard]] EvalStatus Jacobian(double t, std::span<const double> y, std::span<double> values) const;

 private:
  const DaeSystem* system_;
  std::vector<double> inverse_rate_;  // 1 / D_ii
  std::vector<double> zeros_;         // y' = 0
  std::vector<CscPattern::Index> rows_;  // row index of every non-zero
};

}  // namespace shotdyn::solver_support
