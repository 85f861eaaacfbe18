#include "lib/solve/solver.h"

#include <cmath>
#include <cstdio>

#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

std::string Text(double value) { return FormatSignificant(value, 9); }

// Each returns false and sets *error (when given) on the first option out of range.
bool Fails(std::string* error, std::string message) {
  if (error != nullptr) *error = "SolverOptions::" + std::move(message);
  return false;
}
bool Positive(double value, const char* name, std::string* error) {
  if (value > 0.0 && std::isfinite(value)) return true;
  return Fails(error, std::string(name) + " = " + Text(value) + ": expected a finite value > 0");
}
bool NonNegative(double value, const char* name, std::string* error) {
  if (value >= 0.0 && std::isfinite(value)) return true;
  return Fails(error, std::string(name) + " = " + Text(value) + ": expected a finite value >= 0");
}

}  // namespace

bool SolverOptions::IsValid(std::string* error) const {
  if (!Positive(rtol, "rtol", error) || !Positive(atol_position_m, "atol_position_m", error) ||
      !Positive(atol_velocity_m_s, "atol_velocity_m_s", error) ||
      !Positive(atol_orientation, "atol_orientation", error) ||
      !Positive(atol_angular_velocity_rad_s, "atol_angular_velocity_rad_s", error) ||
      !Positive(atol_energy_j, "atol_energy_j", error) || !Positive(atol_multiplier, "atol_multiplier", error) ||
      !NonNegative(initial_step_s, "initial_step_s", error) || !NonNegative(max_step_s, "max_step_s", error) ||
      !NonNegative(max_wall_time_s, "max_wall_time_s", error))
    return false;
  if (max_order < 1 || max_order > 5)
    return Fails(error, "max_order = " + std::to_string(max_order) +
                            ": expected 1..5 (the BDF orders SUNDIALS supports)");
  if (klu_ordering < 0 || klu_ordering > 2)
    return Fails(error, "klu_ordering = " + std::to_string(klu_ordering) +
                            ": expected 0 (AMD), 1 (COLAMD) or 2 (natural)");
  if (max_steps <= 0) return Fails(error, "max_steps = " + std::to_string(max_steps) + ": expected > 0");
  if (!NonNegative(fixed_step_s, "fixed_step_s", error)) return false;
  if (!(rho_infinity >= 0.0 && rho_infinity <= 1.0))
    return Fails(error, "rho_infinity = " + Text(rho_infinity) + ": expected a value in [0, 1]");
  if (!(newton_tolerance > 0.0 && newton_tolerance <= 1.0))
    return Fails(error, "newton_tolerance = " + Text(newton_tolerance) + ": expected a value in (0, 1]");
  if (!NonNegative(jacobian_max_turn_rad, "jacobian_max_turn_rad", error)) return false;
  if (newton_min_iterations < 1 || newton_min_iterations > 4)
    return Fails(error, "newton_min_iterations = " + std::to_string(newton_min_iterations) +
                            ": expected 1..4 (IDA's Newton makes at most 4 iterations an attempt)");
  return true;
}

const char* ToString(NewtonLinearSolver kind) {
  return kind == NewtonLinearSolver::kKluReduced ? "klu-reduced" : "klu";
}

std::string ToString(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kSuccess: return "success";
    case TerminationReason::kTooMuchWork: return "too much work (step limit reached)";
    case TerminationReason::kErrorTestFailures: return "repeated error test failures";
    case TerminationReason::kConvergenceFailures: return "repeated Newton convergence failures";
    case TerminationReason::kResidualFailure: return "residual evaluation failed";
    case TerminationReason::kSetupFailure: return "solver set-up failed";
    case TerminationReason::kStoppedByObserver: return "stopped by the output observer";
    case TerminationReason::kWallClockLimit: return "wall-clock limit reached";
    case TerminationReason::kInterrupted: return "interrupted";
  }
  return "unknown";
}

SolverOptions WithRtol(const SolverOptions& options, double rtol) {
  SolverOptions o = options;
  const double scale = rtol / options.rtol;
  o.rtol = rtol;
  o.atol_position_m *= scale;
  o.atol_velocity_m_s *= scale;
  o.atol_orientation *= scale;
  o.atol_angular_velocity_rad_s *= scale;
  o.atol_energy_j *= scale;
  return o;
}

std::string Solver::Refusal(const DaeSystem& /*system*/) const { return {}; }

}  // namespace shotdyn
