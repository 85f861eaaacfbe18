#pragma once
// What a `shotdyn converge` study writes and prints once its runs are done: converge.csv
// (one row per run), summary.json (the plan, the verdict per launch parameter, the runs'
// status) and the report table on stdout.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/converge_analysis.h"
#include "apps/shotdyn/converge_command.h"
#include "apps/shotdyn/converge_plan.h"

namespace shotdyn {

/// How the runs went.
struct ConvergeRunsDone {
  bool all_ok = false;  ///< every run ok and its shot left the bore
  double wall_s = 0;    ///< the study's wall time
  int workers = 1;      ///< runs at a time
};

/// converge.csv: one row per run (plan.jobs order).
[[nodiscard]] std::string ConvergeCsv(const ConvergePlan& plan, const ConvergeAnalysis& analysis);

/// summary.json's document.
[[nodiscard]] nlohmann::json ConvergeSummary(const ConvergeCommandOptions& options, const ConvergePlan& plan,
                                             const ConvergeAnalysis& analysis, const ConvergeRunsDone& done);

/// The report on stdout (and each run that is not ok on stderr).
void PrintConvergeReport(const ConvergeCommandOptions& options, const ConvergePlan& plan,
                         const ConvergeAnalysis& analysis, const ConvergeRunsDone& done,
                         const std::filesystem::path& final_dir);

}  // namespace shotdyn
