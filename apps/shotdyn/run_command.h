#pragma once
// `shotdyn run`: read a case, build the model, integrate, record, write outputs.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

/// Exit codes of the shotdyn program (also in README and docs/running.md). Every code
/// but 1 and 2 leaves a complete output folder; all but 0 mark it `"complete": false`.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitBadInput = 2;       ///< nothing written
inline constexpr int kExitSolverFailure = 3;  ///< the integrator failed (including the step limit)
inline constexpr int kExitWallClockLimit = 4; ///< stopped at run.wall_clock_limit / --wall-clock-limit
/// Stopped by a signal: 128 + its number, as shells report it (130 SIGINT, 143 SIGTERM).
inline constexpr int kExitSignalBase = 128;

struct RunCommandOptions {
  std::optional<std::string> case_path;  ///< none = the built-in default case
  std::optional<std::string> output_dir; ///< none = out/<case name>
  std::optional<std::string> solver;     ///< overrides run.solver
  std::vector<std::string> overrides;    ///< --set key=value, applied before validation (lib/io/case_overrides.h)
  std::optional<double> wall_clock_limit_s;  ///< overrides run.wall_clock_limit [s], > 0
  /// Stop request polled by the solver (normally InterruptFlag()); null = none.
  const std::atomic<bool>* interrupt = nullptr;
  /// The signal that set `interrupt`, for the exit code; 0 = none (exit 130 then).
  int (*interrupt_signal)() = nullptr;
  bool quiet = false;
  bool paraview = false;  ///< --paraview: as `--set output.paraview=true`
  /// With a [sensitivity] table (or `shotdyn sensitivity`): how (∂F/∂y) s + (∂F/∂y') s' is
  /// evaluated ("central", "forward", "jacobian"; JacobianActionMethod) and the sensitivities'
  /// tolerances as a factor of the state's (SensitivityRequest::tolerance_factor).
  std::string sensitivity_jacobian = "central";
  double sensitivity_tolerance_factor = 1.0;
  /// "staggered" (default) or "simultaneous": IDAS' sensitivity corrector (SensitivityRequest).
  std::string sensitivity_corrector = "staggered";
  /// `shotdyn sensitivity`: a case without sensitivity parameters is bad input.
  bool require_sensitivity = false;
};

/// Runs the command and returns the process exit code; prints errors to stderr.
[[nodiscard]] int RunCommand(const RunCommandOptions& options);

}  // namespace shotdyn
