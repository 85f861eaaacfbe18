// shotdyn — in-bore dynamics of spinning, flexible projectiles.
//
//   shotdyn run [CASE.toml] [-o DIR] [--solver NAME] [--quiet]
//
// With no case file, `run` fires the built-in default case. Exit codes:
// 0 success, 1 internal error, 2 bad input (nothing written), 3 integration failed.

#include <iostream>

#include <CLI/CLI.hpp>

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
  cmd->add_flag("-q,--quiet", run.quiet, "Print only the result lines");
  cmd->add_option("--set", run.overrides, "Override a case key before validation: KEY=VALUE (repeatable), e.g. "
                                           "--set part.penetrator.material.E=400e9 --set band.front.clearance=3e-4")
      ->allow_extra_args(false);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : shotdyn::kExitBadInput;
  }
  if (!case_path.empty()) run.case_path = case_path;
  if (!output_dir.empty()) run.output_dir = output_dir;
  if (!solver.empty()) run.solver = solver;
  return shotdyn::RunCommand(run);
}
