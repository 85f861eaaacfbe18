#include "apps/shotdyn/converge_plan.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "apps/shotdyn/default_case.h"
#include "lib/io/number_text.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

constexpr double kMinFactor = 1.2;  // below it successive meshes differ by less than rounding can resolve

bool PlainName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::string CaseText(const std::optional<std::string>& path) {
  if (!path) return std::string(DefaultCaseToml());
  std::ifstream in(*path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

InputError OptionError(const std::string& option, const std::string& message) {
  return InputError("option '" + option + "'", "", 0, message);
}

void CheckOptions(const ConvergeCommandOptions& options) {
  if (options.levels < 3)
    throw OptionError("--levels", "a convergence study needs at least 3 meshes, got " + std::to_string(options.levels));
  if (!(options.factor >= kMinFactor) || !std::isfinite(options.factor))
    throw OptionError("--factor", "the refinement factor must be at least " + FormatDouble(kMinFactor) + ", got " +
                                      FormatDouble(options.factor));
}

// The flexible parts, then the barrel if the case has one; refuses a case without a bore or
// without a flexible part, and load stations given by a node index.
std::vector<RefinedMesh> RefinedMeshes(const CaseSpec& base, const std::string& source) {
  if (!base.bore.present)
    throw InputError(source, "bore", 0,
                     "the case has no [bore]: a convergence study compares launch parameters at shot exit, "
                     "which needs a bore for the shot to leave");
  if (base.run.shot_model == RunSpec::ShotModel::kRigid)
    throw InputError(source, "run.shot_model", 0, "a rigid shot has no mesh to refine (expected \"flexible\")");
  std::vector<RefinedMesh> meshes;
  for (size_t i = 0; i < base.parts.size(); ++i)
    if (base.parts[i].model == PartSpec::Model::kFlexible)
      meshes.push_back({base.parts[i].name,
                        PlainName(base.parts[i].name) ? "part." + base.parts[i].name + ".elements"
                                                      : "part[" + std::to_string(i) + "].elements",
                        "part '" + base.parts[i].name + "'", base.parts[i].elements});
  if (meshes.empty())
    throw InputError(source, "part.model", 0, "every part is rigid: there is no mesh to refine");
  // The barrel is refined with the shot: the muzzle's motion at exit depends on its mesh.
  if (base.barrel.present) meshes.push_back({"barrel", "barrel.elements", "the barrel", base.barrel.elements});
  // A node given by index is a different station on a refined mesh: refuse it rather than
  // compare different load positions. Node 0 (the rear end) and stations given by `x` are
  // the same on every mesh.
  auto check_ref = [&](const NodeRef& r, const std::string& key) {
    if (r.node && !r.x_m && *r.node != 0)
      throw InputError(source, key + ".node", 0,
                       "node " + std::to_string(*r.node) +
                           " by index is a different station on each refined mesh; give its station with `x` instead");
  };
  for (size_t i = 0; i < base.pins.size(); ++i) check_ref(base.pins[i].at, "pin[" + std::to_string(i) + "]");
  for (size_t i = 0; i < base.drives.size(); ++i) check_ref(base.drives[i].at, "spin_drive[" + std::to_string(i) + "]");
  for (size_t i = 0; i < base.forces.size(); ++i) check_ref(base.forces[i].at, "nodal_force[" + std::to_string(i) + "]");
  return meshes;
}

// Level k: elements × F^k, rounded; every level strictly finer than the one before. Then the
// tolerance run: the finest mesh at rtol and every atol / kConvergeToleranceDivisor.
std::vector<ConvergeJob> LevelRuns(const ConvergeCommandOptions& options, const ConvergePlan& plan) {
  std::vector<ConvergeJob> levels;
  for (int k = 0; k < options.levels; ++k) {
    ConvergeJob job;
    job.name = "level_" + std::to_string(k);
    job.level = k;
    job.overrides = plan.user;
    for (const RefinedMesh& mesh : plan.meshes) {
      const double n = std::round(mesh.elements * std::pow(options.factor, k));
      if (n > 100000) throw InputError(plan.source, mesh.key, 0, job.name + " would need " + FormatDouble(n) +
                                                                  " elements (at most 100000): use fewer levels or a smaller factor");
      const int elements = static_cast<int>(n);
      if (k > 0 && elements <= levels.back().elements[job.elements.size()])
        throw OptionError("--factor", "factor " + FormatDouble(options.factor) + " does not refine " +
                                          mesh.what + " (" + std::to_string(mesh.elements) +
                                          " elements) at every level once rounded: use a larger factor");
      job.elements.push_back(elements);
      job.overrides.push_back({mesh.key, std::to_string(elements)});
    }
    levels.push_back(std::move(job));
  }
  ConvergeJob tol = levels.back();
  tol.name = "tolerance";
  tol.tolerance = true;
  const SolverOptions tight = WithRtol(plan.base.solver, plan.base.solver.rtol / kConvergeToleranceDivisor);
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
           {"solver.rtol", tight.rtol},
           {"solver.atol_position", tight.atol_position_m},
           {"solver.atol_velocity", tight.atol_velocity_m_s},
           {"solver.atol_orientation", tight.atol_orientation},
           {"solver.atol_angular_velocity", tight.atol_angular_velocity_rad_s}})
    tol.overrides.push_back({key, FormatDouble(value)});
  levels.push_back(std::move(tol));
  return levels;
}

// An ensemble: every run of the levels once per member, member m with the same seeded
// perturbations at every level (common random numbers: the members' sampling noise then
// cancels from the differences between levels, which the analysis needs).
std::vector<ConvergeJob> MemberRuns(const ConvergePlan& plan) {
  std::vector<ConvergeJob> jobs;
  for (int m = 0; m < plan.ensemble.members; ++m) {
    const std::vector<CaseOverride> member = MemberOverrides(plan.ensemble, plan.base_values, m);
    for (const ConvergeJob& p : plan.level_runs) {
      ConvergeJob job = p;
      job.member = m;
      if (plan.ensemble.members > 1) job.name += MemberSuffix(m);
      job.overrides.insert(job.overrides.end(), member.begin(), member.end());
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

}  // namespace

ConvergePlan PlanConvergeStudy(const ConvergeCommandOptions& options) {
  ConvergePlan plan;
  plan.source = options.case_path ? *options.case_path : std::string("<built-in default>");
  CheckOptions(options);
  for (const std::string& o : options.overrides) plan.user.push_back(ParseOverride(o));
  if (options.solver) plan.user.push_back({"run.solver", *options.solver});  // checked by the reader like any key
  const auto names = SolverNames();
  auto read = [&](const std::vector<CaseOverride>& overrides) {
    return options.case_path ? ReadCaseFile(*options.case_path, names, overrides)
                             : ReadCaseString(DefaultCaseToml(), plan.source, names, overrides);
  };
  plan.base = read(plan.user);
  plan.meshes = RefinedMeshes(plan.base, plan.source);
  plan.level_runs = LevelRuns(options, plan);
  plan.ensemble = ParseEnsemble(options.ensemble, options.perturb, options.seed);
  if (!plan.ensemble.perturb.empty())
    plan.base_values = EnsembleBaseValues(
        plan.ensemble, ApplyOverridesToText(CaseText(options.case_path), plan.source, plan.user), plan.source);
  plan.jobs = MemberRuns(plan);
  // Every run's case is valid and builds, so no child fails on input once started.
  for (const ConvergeJob& job : plan.jobs) {
    try {
      const CaseSpec spec = read(job.overrides);
      const ShotModel model(spec);
      if (const std::string why = CreateSolver(spec.run.solver, spec.solver)->Refusal(model); !why.empty())
        throw InputError(plan.source, "run.solver", 0, "solver '" + spec.run.solver + "' cannot take this case: " + why);
    } catch (const std::invalid_argument& e) {
      throw InputError(plan.source, "", 0, job.name + ": " + e.what());
    }
  }
  return plan;
}

}  // namespace shotdyn
