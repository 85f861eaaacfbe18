// shotdyn — in-bore dynamics of spinning, flexible projectiles.
//
//   shotdyn run [CASE.toml] [-o DIR] [--solver NAME] [--wall-clock-limit S] [--quiet]
//
// With no case file, `run` fires the built-in default case. Exit codes (docs/running.md):
// 0 success, 1 internal error, 2 bad input (nothing written), 3 integration failed,
// 4 wall-clock limit reached, 128 + N stopped by signal N (130 SIGINT, 143 SIGTERM).

#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/shotdyn/interrupt.h"
#include "apps/shotdyn/run_command.h"

int main(int argc, char** argv) {
  CLI::App app{"shotdyn: in-bore dynamics of spinning, flexible projectiles"};
  app.require_subcommand(1);
  shotdyn::RunCommandOptions run;
  std::string case_path, output_dir, solver;
  auto* cmd = app.add_subcommand("run", "Run a case (the built-in default when no CASE is given)");
  cmd->add_option("case", case_path, "Case file (TOML, SI units; see docs/case-reference.md)");
  cmd->add_option("-o,--output", output_dir, "Output folder (default: out/<case name>)");
  cmd->add_option("--solver", solver, "Integrator, overriding run.solver (e.g. ida-klu, ida-dense)");
  double wall_clock_limit_s = 0.0;
  auto* limit = cmd->add_option("--wall-clock-limit", wall_clock_limit_s,
                                "Wall-clock budget [s], overriding run.wall_clock_limit; the run stops there (exit 4)");
  cmd->add_flag("-q,--quiet", run.quiet, "Print only the result lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : shotdyn::kExitBadInput;
  }
  if (!case_path.empty()) run.case_path = case_path;
  if (!output_dir.empty()) run.output_dir = output_dir;
  if (!solver.empty()) run.solver = solver;
  if (limit->count() > 0) run.wall_clock_limit_s = wall_clock_limit_s;  // range checked by RunCommand
  // SIGINT / SIGTERM from here on stop the run cleanly instead of killing it.
  const shotdyn::InterruptHandler interrupt_handler;
  run.interrupt = &shotdyn::InterruptFlag();
  run.interrupt_signal = &shotdyn::InterruptSignal;
  return shotdyn::RunCommand(run);
}
