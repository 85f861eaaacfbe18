#include "lib/solve/solver.h"

namespace shotdyn {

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
