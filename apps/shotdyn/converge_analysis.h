#pragma once
// The verdict of a `shotdyn converge` study once its runs are done: per launch parameter at
// shot exit, its value per level (the ensemble members' mean and spread), the tolerance
// run's value, its scale (models/output/launch_scale.h), and the grid-convergence analysis
// of the levels (lib/analysis/grid_convergence.h): kind, observed order, Richardson value,
// GCI, and whether the time-integration error is below the discretisation error.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/converge_command.h"
#include "apps/shotdyn/converge_plan.h"
#include "lib/analysis/grid_convergence.h"

namespace shotdyn {

/// A launch parameter at exit: a numeric leaf of summary.json's `launch` section.
struct LaunchParameter {
  std::string name;     ///< e.g. "pitch_rate_rad_s", "bend_by_part_m.sabot"
  std::string pointer;  ///< JSON pointer into summary.json
};

/// The launch parameters of one summary, in a fixed order: every number under
/// /launch/at_exit (nested tables flattened with '.'), then /launch/max_bend_in_bore_m.
[[nodiscard]] std::vector<LaunchParameter> LaunchParameters(const nlohmann::json& summary);

/// The parameter's value in a run; NaN when the run is not ok or has no such value.
[[nodiscard]] double LaunchValue(const ConvergeJob& job, const LaunchParameter& p);

/// One launch parameter's verdict.
struct ParameterVerdict {
  std::string name;
  std::vector<double> values;  ///< per level, coarse to fine: the members' mean (NaN when a member has none)
  std::vector<double> spread;  ///< per level: the members' sample standard deviation (0 for one member)
  double tol_value = 0;        ///< the tolerance runs' mean
  double scale = 0;            ///< LaunchParameterScale at the finest mesh
  std::string scale_basis;
  std::string kind;            ///< of the finest triple; "missing" when a level has no value
  bool monotone = false;       ///< every triple monotone or converged
  // The rest only when kind != "missing":
  std::vector<TripleConvergence> triples;  ///< finest first
  double order = 0, richardson = 0, gci = 0;  ///< of the finest triple
  double tol_diff = 0;         ///< |tolerance value − finest level's value|
  double disc = 0;             ///< the finest mesh's discretisation error
  bool tol_below = false;      ///< tol_diff < disc
};

struct ConvergeAnalysis {
  std::vector<LaunchParameter> parameters;  ///< those of the last run's summary
  /// The element size relative to the base mesh per level: the geometric mean over the
  /// refined meshes of N_base / N_level (1 at level 0; exactly F^-k when no count is rounded).
  std::vector<double> h;
  std::vector<ParameterVerdict> verdicts;  ///< one per parameter, in `parameters` order
};

/// The analysis of the study's runs (plan.jobs with their outcomes).
[[nodiscard]] ConvergeAnalysis AnalyseConvergeStudy(const ConvergeCommandOptions& options, const ConvergePlan& plan);

}  // namespace shotdyn
