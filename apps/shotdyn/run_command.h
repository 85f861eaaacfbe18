#pragma once
// `shotdyn run`: read a case, build the model, integrate, record, write outputs.

#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

/// Exit codes of the shotdyn program (also in README and docs/).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSolverFailure = 3;

struct RunCommandOptions {
  std::optional<std::string> case_path;  ///< none = the built-in default case
  std::optional<std::string> output_dir; ///< none = out/<case name>
  std::optional<std::string> solver;     ///< overrides run.solver
  std::vector<std::string> overrides;    ///< --set key=value, applied before validation (lib/io/case_overrides.h)
  bool quiet = false;
};

/// Runs the command and returns the process exit code; prints errors to stderr.
[[nodiscard]] int RunCommand(const RunCommandOptions& options);

}  // namespace shotdyn
