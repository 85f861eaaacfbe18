// [solver]: tolerances, order and step limits, generalised-alpha; run.wall_clock_limit.
#include <limits>
#include <string>

#include "lib/io/case/case_sections.h"

namespace shotdyn::case_reading {
namespace {

SolverOptions ReadSolverTable(const Table& t) {
  SolverOptions o;
  o.rtol = t.NumberOr("rtol", o.rtol, "a number in (0, 1)", [](double v) { return v > 0.0 && v < 1.0; });
  o.atol_position_m = t.NumberOr("atol_position", o.atol_position_m, "a positive number [m]", kPositive);
  o.atol_velocity_m_s = t.NumberOr("atol_velocity", o.atol_velocity_m_s, "a positive number [m/s]", kPositive);
  o.atol_orientation =
      t.NumberOr("atol_orientation", o.atol_orientation, "a positive number (quaternion components)", kPositive);
  o.atol_angular_velocity_rad_s =
      t.NumberOr("atol_angular_velocity", o.atol_angular_velocity_rad_s, "a positive number [rad/s]", kPositive);
  o.max_order = static_cast<int>(t.OptionalInteger("max_order", 1, 5, "an integer in 1..5").value_or(o.max_order));
  o.max_steps = static_cast<long>(
      t.OptionalInteger("max_steps", 1, std::numeric_limits<long>::max(), "a positive integer").value_or(o.max_steps));
  o.initial_step_s =
      t.NumberOr("initial_step", o.initial_step_s, "a non-negative number [s] (0 = the solver's choice)", kNonNegative);
  o.max_step_s = t.NumberOr("max_step", o.max_step_s, "a non-negative number [s] (0 = unlimited)", kNonNegative);
  o.rho_infinity = t.NumberOr("rho_infinity", o.rho_infinity, "a number in [0, 1] (generalised-alpha spectral radius)",
                              [](double v) { return v >= 0.0 && v <= 1.0; });
  o.fixed_step_s =
      t.NumberOr("fixed_step", o.fixed_step_s, "a non-negative number [s] (generalised-alpha step; 0 = none)", kNonNegative);
  o.atol_multiplier = t.NumberOr("atol_multiplier", o.atol_multiplier,
                                 "a positive number (constraint and drive multipliers, Newton tests only)", kPositive);
  o.newton_tolerance = t.NumberOr("newton_tolerance", o.newton_tolerance,
                                  "a number in (0, 1] (IDA's Newton convergence coefficient)",
                                  [](double v) { return v > 0.0 && v <= 1.0; });
  o.jacobian_max_turn_rad =
      t.NumberOr("jacobian_max_turn", o.jacobian_max_turn_rad,
                 "a non-negative number [rad] (IDA: a new Newton matrix after this turn; 0 = off)", kNonNegative);
  o.newton_min_iterations = static_cast<int>(
      t.OptionalInteger("newton_min_iterations", 1, 4,
                        "an integer in 1..4 (IDA: Newton iterations a step before its test may accept)")
          .value_or(o.newton_min_iterations));
  o.newton_linear_solver = t.Choice<NewtonLinearSolver>(
      "linear_solver", {{"klu", NewtonLinearSolver::kKlu}, {"klu-reduced", NewtonLinearSolver::kKluReduced}},
      o.newton_linear_solver);
  return o;
}

}  // namespace

SolverOptions ReadSolverOptions(const Table& root, const Table& run) {
  SolverOptions options = ReadSolverTable(root.TableOrEmpty(
      "solver", {"rtol", "atol_position", "atol_velocity", "atol_orientation", "atol_angular_velocity", "max_order",
                 "max_steps", "initial_step", "max_step", "rho_infinity", "fixed_step", "linear_solver",
                 "atol_multiplier", "newton_tolerance", "jacobian_max_turn", "newton_min_iterations"}));
  // A budget for the run, kept with the solver options every solver receives.
  options.max_wall_time_s = run.NumberOr("wall_clock_limit", 0.0,
                                         "a number in (0, 1e9] [s] (the wall-clock budget of the run)",
                                         [](double v) { return v > 0.0 && v <= 1e9; });
  // Each key above has its own range and message; this guard keeps the reader and the solvers
  // from disagreeing should an option gain a rule the keys above do not state.
  if (std::string error; !options.IsValid(&error)) root.Fail("solver", "expected valid solver options: " + error);
  return options;
}

}  // namespace shotdyn::case_reading
