#pragma once
// `shotdyn sensitivity CASE --param KEY [--param KEY]... [--set KEY=VALUE]... [-o DIR]`: exact forward
// sensitivities (IDAS, ida-klu) to case keys the residual is affine in
// (models/sensitivity/case_parameters.h) of the launch values at shot exit, with the
// exit-time correction (models/sensitivity/launch_sensitivity.h), or for a case without a
// bore of the history nodes' positions and velocities at t_end; writes DIR/sensitivity.csv
// (parameter, quantity, value, dq/dp, elasticity p/q dq/dp) and DIR/summary.json.

#include <string>
#include <vector>

namespace shotdyn {

struct SensitivityCommandOptions {
  std::string case_path;
  std::vector<std::string> params;     ///< --param
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied before the keys are read
  std::string output_dir;              ///< empty = out/<case stem>_sensitivity
  /// Sensitivities in IDAS' local error test (SensitivityRequest::error_control); off, they
  /// ride on the state's steps (the plain run's), cheaper and less controlled.
  bool error_control = true;
};

/// Exit 0; 2 (kExitBadInput, nothing written) for an unknown, non-numeric or
/// non-differentiable key or a solver other than ida-klu; 3 when IDAS fails or the shot
/// does not leave the bore.
[[nodiscard]] int SensitivityCommand(const SensitivityCommandOptions& options);

}  // namespace shotdyn
