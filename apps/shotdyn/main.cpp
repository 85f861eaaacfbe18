// shotdyn — in-bore dynamics of spinning, flexible projectiles.
//
//   shotdyn run [CASE.toml] [-o DIR] [--solver NAME] [--wall-clock-limit S] [--set KEY=VALUE]... [--paraview] [--quiet]
//   shotdyn info [CASE.toml] [--set KEY=VALUE]... [--json] [--modes N]
//   shotdyn plot DIR [-o OUT]
//   shotdyn sweep SWEEP.toml [-j N] [-o DIR] [--ensemble M --perturb KEY=REL... [--seed S]] [--quiet]
//   shotdyn converge [CASE.toml] [--levels N] [--factor F] [-j N] [-o DIR] [--set KEY=VALUE]... [--solver NAME]
//                    [--ensemble M --perturb KEY=REL... [--seed S]] [--quiet]
//
// With no case file, `run` fires the built-in default case. Exit codes (docs/running.md):
// 0 success, 1 internal error, 2 bad input (nothing written), 3 integration failed,
// 4 wall-clock limit reached, 128 + N stopped by signal N (130 SIGINT, 143 SIGTERM).

#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/shotdyn/converge_command.h"
#include "apps/shotdyn/info_command.h"
#include "apps/shotdyn/plot_command.h"
#include "apps/shotdyn/interrupt.h"
#include "apps/shotdyn/run_command.h"
#include "apps/shotdyn/sensitivity_command.h"
#include "apps/shotdyn/sweep_comm.h"
#include "apps/shotdyn/sweep_command.h"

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
  cmd->add_flag("--paraview", run.paraview,
                "Also write the snapshots for ParaView (paraview/run.pvd); as --set output.paraview=true");
  cmd->add_option("--set", run.overrides, "Override a case key before validation: KEY=VALUE (repeatable), e.g. "
                                           "--set part.penetrator.material.E=400e9 --set band.front.clearance=3e-4")
      ->allow_extra_args(false);
  shotdyn::SweepCommandOptions sweep;
  std::string sweep_output;
  auto* sweep_cmd = app.add_subcommand("sweep", "Run every variant of a base case listed in a sweep file (docs/workflows.md)");
  sweep_cmd->add_option("sweep", sweep.sweep_path, "Sweep file (TOML)")->required();
  sweep_cmd->add_option("-j,--jobs", sweep.jobs, "Runs at a time (default: the machine's cores)")->check(CLI::Range(1, 4096));
  sweep_cmd->add_option("-o,--output", sweep_output, "Sweep folder (default: out/<sweep name>)");
  sweep_cmd->add_option("--ensemble", sweep.ensemble,
                         "Members per variant: each run M times with seeded --perturb perturbations; ensemble.csv has their mean and spread");
  sweep_cmd->add_option("--perturb", sweep.perturb,
                        "KEY=REL: perturb a real case key by up to ±REL of its value in each member (repeatable)")
      ->allow_extra_args(false);
  sweep_cmd->add_option("--seed", sweep.seed, "Seed of the ensemble's perturbations (default 1)");
  sweep_cmd->add_flag("-q,--quiet", sweep.quiet, "No progress line");
  shotdyn::ConvergeCommandOptions converge;
  std::string converge_case, converge_output, converge_solver;
  auto* converge_cmd = app.add_subcommand(
      "converge", "Mesh-convergence study of a fired case: launch parameters at refined meshes, order, GCI (docs/workflows.md)");
  converge_cmd->add_option("case", converge_case, "Case file (default: the built-in default case)");
  converge_cmd->add_option("--levels", converge.levels, "Meshes, each --factor times finer (at least 3; default 3)");
  converge_cmd->add_option("--factor", converge.factor, "Refinement factor of every flexible part's elements per level (at least 1.2; default 2)");
  converge_cmd->add_option("-j,--jobs", converge.jobs, "Runs at a time (default: the machine's cores)")->check(CLI::Range(1, 4096));
  converge_cmd->add_option("-o,--output", converge_output, "Study folder (default: out/<case name>_converge)");
  converge_cmd->add_option("--set", converge.overrides, "Override a case key in every run: KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  converge_cmd->add_option("--solver", converge_solver, "Integrator for every run, overriding run.solver");
  converge_cmd->add_option("--ensemble", converge.ensemble,
                           "Members per level: each run M times with seeded --perturb perturbations; the analysis takes their mean");
  converge_cmd->add_option("--perturb", converge.perturb,
                           "KEY=REL: perturb a real case key by up to ±REL of its value in each member (repeatable)")
      ->allow_extra_args(false);
  converge_cmd->add_option("--seed", converge.seed, "Seed of the ensemble's perturbations (default 1)");
  converge_cmd->add_flag("-q,--quiet", converge.quiet, "No progress line");
  shotdyn::InfoCommandOptions info;
  std::string info_case;
  auto* info_cmd = app.add_subcommand("info", "Describe the model as built: parts, mass, bands, modes, DAE size");
  info_cmd->add_option("case", info_case, "Case file (default: the built-in default case)");
  info_cmd->add_option("--set", info.overrides, "Override a case key: KEY=VALUE (repeatable)")->allow_extra_args(false);
  info_cmd->add_flag("--json", info.json, "Machine-readable output (JSON on stdout)");
  info_cmd->add_option("--modes", info.modes, "Distinct natural frequencies to list")->check(CLI::Range(1, 1000));
  shotdyn::PlotCommandOptions plot;
  std::string plot_output;
  auto* plot_cmd = app.add_subcommand("plot", "Draw PNG figures of a run, sweep or converge folder (python3-matplotlib)");
  plot_cmd->add_option("dir", plot.dir, "Run folder (history.csv), sweep folder (sweep.csv) or converge folder (converge.csv)")->required();
  plot_cmd->add_option("-o,--output", plot_output, "Figure folder (default: DIR/plots)");
  shotdyn::SensitivityCommandOptions sensitivity;
  auto* sens_cmd = app.add_subcommand("sensitivity", "Exact IDAS forward sensitivities to case keys (ida-klu)");
  sens_cmd->add_option("case", sensitivity.case_path, "Case file")->required();
  sens_cmd->add_option("--param", sensitivity.params,
                       "Case key to differentiate (repeatable; replaces the case's [sensitivity] params), e.g. "
                       "part.rod.material.E")
      ->allow_extra_args(false);
  sens_cmd->add_option("-o,--output", sensitivity.output_dir, "Output folder (default: out/<case name>_sensitivity)");
  sens_cmd->add_option("--set", sensitivity.overrides, "Override a case key first: KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  sens_cmd->add_flag("-q,--quiet", sensitivity.quiet, "Print only the result lines");
  bool sens_error_test = true;
  auto* sens_error_flag = sens_cmd->add_flag("--sensitivity-error-test,!--no-sensitivity-error-test", sens_error_test,
                     "Put the sensitivities in IDAS' error test or leave them out (then they ride on the plain run's "
                     "steps); the default and its measured cost and accuracy: docs/solvers.md");
  sens_cmd->add_option("--sensitivity-tolerance-factor", sensitivity.tolerance_factor,
                       "The sensitivities' tolerances as a factor of the state's (default 1)")
      ->check(CLI::PositiveNumber);
  sens_cmd->add_option("--sensitivity-jacobian", sensitivity.jacobian_action,
                       "How (dF/dy) s + (dF/dy') s' is evaluated: central (directional central difference of the "
                       "residual, default), forward, jacobian (the exact sparse Jacobian, one per step)")
      ->check(CLI::IsMember({"central", "forward", "jacobian"}));
  sens_cmd->add_option("--sensitivity-corrector", sensitivity.corrector,
                       "IDAS' sensitivity corrector: staggered (after the state's Newton iteration, default) or "
                       "simultaneous (in it); measured: docs/solvers.md")
      ->check(CLI::IsMember({"staggered", "simultaneous"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : shotdyn::kExitBadInput;
  }
  if (sens_cmd->parsed()) {
    if (sens_error_flag->count() > 0) sensitivity.error_control = sens_error_test;
    const shotdyn::InterruptHandler interrupt_handler;
    return shotdyn::SensitivityCommand(sensitivity);
  }
  if (plot_cmd->parsed()) {
    if (!plot_output.empty()) plot.output_dir = plot_output;
    std::error_code ec;
    plot.program = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    return shotdyn::PlotCommand(plot);
  }
  if (converge_cmd->parsed()) {
    if (!converge_case.empty()) converge.case_path = converge_case;
    if (!converge_output.empty()) converge.output_dir = converge_output;
    if (!converge_solver.empty()) converge.solver = converge_solver;
    std::error_code ec;
    converge.program = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    if (ec) converge.program = argv[0];
    const shotdyn::InterruptHandler interrupt_handler(shotdyn::SecondSignal::kCount);
    converge.interrupt = &shotdyn::InterruptFlag();
    converge.interrupt_count = &shotdyn::InterruptCount;
    converge.interrupt_signal = &shotdyn::InterruptSignal;
    return shotdyn::ConvergeCommand(converge);
  }
  if (info_cmd->parsed()) {
    if (!info_case.empty()) info.case_path = info_case;
    return shotdyn::InfoCommand(info);
  }
  if (sweep_cmd->parsed()) {
    shotdyn::SweepComm comm(&argc, &argv);  // MPI only under mpirun, in a build with SHOTDYN_MPI
    shotdyn::SweepComm::SetCurrent(&comm);
    if (!sweep_output.empty()) sweep.output_dir = sweep_output;
    std::error_code ec;
    sweep.program = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    if (ec) sweep.program = argv[0];
    // SIGINT / SIGTERM stop the sweep's runs cleanly (a second one kills them); the sweep
    // still writes sweep.csv.
    const shotdyn::InterruptHandler interrupt_handler(shotdyn::SecondSignal::kCount);
    sweep.interrupt = &shotdyn::InterruptFlag();
    sweep.interrupt_count = &shotdyn::InterruptCount;
    sweep.interrupt_signal = &shotdyn::InterruptSignal;
    const int code = shotdyn::SweepCommand(sweep);
    shotdyn::SweepComm::SetCurrent(nullptr);
    return code;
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
