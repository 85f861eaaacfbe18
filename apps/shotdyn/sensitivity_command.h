#pragma once
// `shotdyn sensitivity CASE [--param KEY]... [--set KEY=VALUE]... [-o DIR]`: a run of the case
// with exact forward sensitivities (IDAS, ida-klu) to case keys the residual is affine in
// (models/sensitivity/case_parameters.h) — the same as `shotdyn run` of the case with a
// [sensitivity] table params = [KEY, ...] (--param replaces the table's keys), into
// out/<case stem>_sensitivity by default. Besides the run's outputs it writes
// sensitivity.csv (parameter, quantity, value, dq/dp, elasticity p/q dq/dp: the launch values
// at shot exit with the exit-time correction, models/sensitivity/launch_sensitivity.h, or for
// a case without a bore the history nodes' positions and velocities at t_end),
// sensitivity_history.csv and summary.json's `sensitivity` section
// (models/sensitivity/sensitivity_outputs.h).

#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

struct SensitivityCommandOptions {
  std::string case_path;
  std::vector<std::string> params;     ///< --param; empty = the case's [sensitivity] params
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied before the keys are read
  std::string output_dir;              ///< empty = out/<case stem>_sensitivity
  /// --sensitivity-error-test / --no-sensitivity-error-test: sensitivity.error_test (the
  /// case's, default true, when not given).
  std::optional<bool> error_control;
  double tolerance_factor = 1.0;            ///< SensitivityRequest::tolerance_factor
  std::string jacobian_action = "central";  ///< JacobianActionMethod by name
  std::string corrector = "staggered";      ///< RunCommandOptions::sensitivity_corrector
  bool quiet = false;
};

/// `shotdyn run`'s exit codes; 2 (nothing written) also for an unknown, non-numeric or
/// non-differentiable key, a case without keys to differentiate, or a solver other than ida-klu.
[[nodiscard]] int SensitivityCommand(const SensitivityCommandOptions& options);

/// The override that sets sensitivity.params to `keys` (a TOML array of strings).
[[nodiscard]] std::string SensitivityParamsOverride(const std::vector<std::string>& keys);

}  // namespace shotdyn
