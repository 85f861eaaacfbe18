#pragma once
// `shotdyn plot DIR [-o OUT]`: paper-style PNG figures of a run folder or a sweep
// folder, drawn by tools/plot_run.py under Debian's /usr/bin/python3 (which sees
// python3-matplotlib). The figures are listed in docs/workflows.md.

#include <optional>
#include <string>

namespace shotdyn {

struct PlotCommandOptions {
  std::string dir;
  std::optional<std::string> output_dir;  ///< none = DIR/plots
  std::string program;                    ///< this executable (to find an installed script)
};

/// 0 figures written; 2 DIR is not a run or sweep folder; 1 Python, matplotlib or the
/// script is missing, or the script failed.
[[nodiscard]] int PlotCommand(const PlotCommandOptions& options);

}  // namespace shotdyn
