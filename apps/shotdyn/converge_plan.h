#pragma once
// The plan of a `shotdyn converge` study (apps/shotdyn/converge_command.h), made from its
// options before anything runs: the case read with the user's overrides and checked, the
// meshes the study refines, one run per level with its refined element counts, the
// tolerance run at the finest mesh, and each of those once per ensemble member. Every run's
// case is checked to read and build, so no child fails on input once started.

#include <string>
#include <vector>

#include "apps/shotdyn/child_runs.h"
#include "apps/shotdyn/converge_command.h"
#include "apps/shotdyn/ensemble.h"
#include "lib/io/case_overrides.h"
#include "lib/io/case_reader.h"

namespace shotdyn {

/// The tolerance run: rtol and every atol / 100.
inline constexpr double kConvergeToleranceDivisor = 100.0;

/// A mesh the study refines: a flexible part of the shot, or the barrel.
struct RefinedMesh {
  std::string name;  ///< the part's name, or "barrel"
  std::string key;   ///< its element count's case key, e.g. "part.penetrator.elements"
  std::string what;  ///< for messages: "part 'penetrator'", "the barrel"
  int elements = 0;  ///< the count read from the case (level 0)
};

/// One `shotdyn run` of the study: a mesh level, or the tolerance run at the finest mesh.
struct ConvergeJob {
  std::string name;  ///< level_K or tolerance (+ MemberSuffix in an ensemble)
  int level = 0;
  int member = 0;  ///< ensemble member
  bool tolerance = false;
  std::vector<int> elements;  ///< per refined mesh, in ConvergePlan::meshes order
  std::vector<CaseOverride> overrides;
  ChildRunOutcome outcome;  ///< filled in once it has run
};

struct ConvergePlan {
  std::string source;                ///< the case path, or "<built-in default>"
  CaseSpec base;                     ///< the case with the user's overrides
  std::vector<CaseOverride> user;    ///< --set, then --solver as run.solver
  std::vector<RefinedMesh> meshes;   ///< the flexible parts, then the barrel if the case has one
  std::vector<ConvergeJob> level_runs;  ///< one per level, then the tolerance run
  std::vector<ConvergeJob> jobs;     ///< what runs: each of `level_runs` once per ensemble member
  EnsembleSpec ensemble;
  std::vector<double> base_values;   ///< of each perturbed key, in the case with the user's overrides
};

/// Checks the options and the case and plans the study. Throws InputError naming the
/// option or key (nothing has run or been written then).
[[nodiscard]] ConvergePlan PlanConvergeStudy(const ConvergeCommandOptions& options);

}  // namespace shotdyn
