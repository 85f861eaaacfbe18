// [run] (end time, solver, shot exit, spin reference) and [initial].
#include <algorithm>
#include <string>
#include <utility>

#include "lib/io/case/case_sections.h"

namespace shotdyn::case_reading {
namespace {

InitialSpec ReadInitialTable(const Table& t) {
  InitialSpec initial;
  initial.spin_rate_rad_s = t.NumberOr("spin_rate", 0.0, "a finite number [rad/s]", kAnyFinite);
  if (const auto v = t.OptionalNumbers("velocity", "[vx, vy, vz] in m/s", kAnyFinite, 3)) {
    initial.velocity_x_m_s = (*v)[0];
    initial.velocity_y_m_s = (*v)[1];
    initial.velocity_z_m_s = (*v)[2];
  }
  if (const auto w = t.OptionalNumbers("angular_velocity", "[wx, wy, wz] in rad/s", kAnyFinite, 3)) {
    initial.angular_velocity_x_rad_s = (*w)[0];
    initial.angular_velocity_y_rad_s = (*w)[1];
    initial.angular_velocity_z_rad_s = (*w)[2];
  }
  initial.seated = t.OptionalBool("seated").value_or(initial.seated);
  return initial;
}

}  // namespace

Table RunTable(const Table& root) {
  return root.TableOrEmpty(
      "run", {"t_end", "solver", "spin_reference", "stop_at_shot_exit", "after_exit", "shot_model", "wall_clock_limit"});
}

RunSpec ReadRun(const Table& run, const std::vector<std::string>& solver_names) {
  RunSpec spec;
  spec.shot_model = run.Choice<RunSpec::ShotModel>(
      "shot_model", {{"flexible", RunSpec::ShotModel::kFlexible}, {"rigid", RunSpec::ShotModel::kRigid}},
      RunSpec::ShotModel::kFlexible);
  spec.t_end_s = run.Number("t_end", "a positive number [s] (the end time)", kPositive);
  spec.stop_at_shot_exit = run.OptionalBool("stop_at_shot_exit").value_or(spec.stop_at_shot_exit);
  if (spec.stop_at_shot_exit) {
    spec.after_exit_s = run.NumberOr("after_exit", 0.0, "a non-negative number [s]", kNonNegative);
  } else {
    run.Reject("after_exit", "with stop_at_shot_exit = false");
  }
  std::vector<std::string_view> solvers(solver_names.begin(), solver_names.end());
  const std::string solver_expectation =
      solvers.empty() ? std::string("a solver name (none are registered)") : "one of " + JoinQuoted(solvers, '"');
  if (const auto solver = run.OptionalString("solver", solver_expectation)) {
    if (std::find(solvers.begin(), solvers.end(), *solver) == solvers.end()) {
      std::string message = "expected " + solver_expectation + ", got " + Quoted(*solver, '"');
      if (const auto best = Closest(*solver, solvers)) message += "; did you mean " + Quoted(*best, '"') + "?";
      run.Fail("solver", std::move(message));
    }
    spec.solver = *solver;
  } else if (std::find(solvers.begin(), solvers.end(), spec.solver) == solvers.end()) {
    run.FailMissing("solver", solver_expectation + " (the default " + Quoted(spec.solver, '"') +
                                  " is not available)");
  }
  return spec;
}

void ReadSpinReference(const Table& run, const std::vector<PartSpec>& parts, RunSpec& spec) {
  if (const auto reference = run.OptionalTable("spin_reference", kNodeRefKeys)) {
    const NodeRef ref = ReadNodeRef(*reference, parts);
    spec.spin_reference_part = ref.part;
    spec.spin_reference_node = ref.node;
    spec.spin_reference_x_m = ref.x_m;
  } else {
    spec.spin_reference_part = parts.front().name;  // the model takes a drive's node there, else node 0
  }
}

InitialSpec ReadInitial(const Table& root) {
  return ReadInitialTable(root.TableOrEmpty("initial", {"spin_rate", "velocity", "angular_velocity", "seated"}));
}

}  // namespace shotdyn::case_reading
