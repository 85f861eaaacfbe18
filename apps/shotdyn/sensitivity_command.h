#pragma once
// `shotdyn sensitivity CASE --param KEY [--param KEY]... [-o DIR]`: exact forward
// sensitivities (IDAS, ida-klu) of the history nodes' positions and velocities at t_end
// to case keys the residual is affine in (models/sensitivity/case_parameters.h); writes
// DIR/sensitivity.csv (parameter, quantity, value, dq/dp, elasticity p/q dq/dp) and
// DIR/summary.json. Not yet: launch values at shot exit with the exit-time correction, so a
// case with a bore (a fired round) is refused.

#include <string>
#include <vector>

namespace shotdyn {

struct SensitivityCommandOptions {
  std::string case_path;
  std::vector<std::string> params;     ///< --param
  std::string output_dir;              ///< empty = out/<case stem>_sensitivity
};

/// Exit 0; 2 (kExitBadInput, nothing written) for an unknown, non-numeric or
/// non-differentiable key, a solver other than ida-klu, or a fired case; 3 when IDAS fails.
[[nodiscard]] int SensitivityCommand(const SensitivityCommandOptions& options);

}  // namespace shotdyn
