#include "apps/shotdyn/run_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/default_case.h"
#include "apps/shotdyn/launch_report.h"
#include "apps/shotdyn/progress.h"
#include "lib/io/case_input.h"
#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"
#include "models/sensitivity/case_parameters.h"
#include "models/sensitivity/sensitivity_outputs.h"
#include "solvers/ida/ida_solver.h"
#include "models/output/case_run.h"
#include "models/shot/shot_model.h"
#include "solvers/case_refusal.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

std::string DefaultOutputName(const RunCommandOptions& o) {
  if (!o.case_path) return "default";
  return fs::path(*o.case_path).stem().string();
}

/// The case's sensitivity parameters as differentiable systems; InputError / NotAffineError
/// (the key named) when they cannot be integrated or differentiated.
std::unique_ptr<AffineSensitivity> MakeRunSensitivity(const CaseSpec& spec, const ShotModel& model,
                                                      const std::string& case_text, const RunCommandOptions& options) {
  if (spec.run.solver != "ida-klu")
    throw InputError(spec.source, "run.solver", 0,
                     "ida-klu for sensitivities (IDAS forward sensitivities with the KLU Newton matrix; "
                     "[sensitivity] or --param asks for them), got " + spec.run.solver);
  if (spec.output.energy_audit)
    throw InputError(spec.source, "output.energy_audit", 0,
                     "false with sensitivities (the audit's work states are not differentiated)");
  JacobianActionMethod method = JacobianActionMethod::kCentralDifference;
  if (!ParseJacobianActionMethod(options.sensitivity_jacobian, method))
    throw InputError(spec.source, "--sensitivity-jacobian", 0,
                     "central, forward or jacobian, got " + options.sensitivity_jacobian);
  if (options.sensitivity_corrector != "staggered" && options.sensitivity_corrector != "simultaneous")
    throw InputError(spec.source, "--sensitivity-corrector", 0,
                     "staggered or simultaneous, got " + options.sensitivity_corrector);
  return MakeCaseSensitivity(model, case_text, spec.source, SolverNames(), spec.sensitivity.params, 0.0, method);
}

std::string SensitivitySolverJson(const CaseSpec& spec, const RunCommandOptions& options,
                                  const SensitivityStatistics& st) {
  return nlohmann::json{{"error_test", spec.sensitivity.error_test},
                        {"tolerance_factor", options.sensitivity_tolerance_factor},
                        {"jacobian_action", options.sensitivity_jacobian},
                        {"corrector", options.sensitivity_corrector},
                        {"residual_calls", st.residual_calls},
                        {"newton_iterations", st.newton_iterations},
                        {"convergence_failures", st.convergence_failures},
                        {"error_test_failures", st.error_test_failures}}
      .dump();
}

void PrintSensitivityLine(const AffineSensitivity& sensitivity, const SensitivityOutputs& outputs,
                          const SensitivityStatistics& st) {
  std::printf("  sensitivities to %d parameter%s%s (%ld sensitivity residual calls, %ld model residuals): "
              "sensitivity.csv, sensitivity_history.csv, summary.json 'sensitivity'\n",
              sensitivity.ParameterCount(), sensitivity.ParameterCount() == 1 ? "" : "s",
              !outputs.Fired()    ? " at the last output"
              : outputs.Complete() ? " at shot exit"
                                   : " (the shot did not leave the bore: none at exit)",
              st.residual_calls, sensitivity.ResidualEvaluations());
}

}  // namespace

int RunCommand(const RunCommandOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  CaseSpec spec;
  std::string case_text;
  try {
    const auto names = SolverNames();
    std::vector<CaseOverride> overrides;
    for (const std::string& o : options.overrides) overrides.push_back(ParseOverride(o));
    if (options.paraview) overrides.push_back(CaseOverride{"output.paraview", "true"});  // validated like the key
    CaseInput input = options.case_path ? ReadCaseInputFile(*options.case_path, names, overrides)
                                        : ReadCaseInputString(DefaultCaseToml(), "<built-in default>", names, overrides);
    spec = std::move(input.spec);
    case_text = std::move(input.text);
    if (options.solver) {
      if (std::find(names.begin(), names.end(), *options.solver) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        std::cerr << "shotdyn: error: option '--solver': unknown solver '" << *options.solver
                  << "'; expected one of: " << list << "\n";
        return kExitBadInput;
      }
      spec.run.solver = *options.solver;
    }
    if (options.wall_clock_limit_s) {
      const double limit = *options.wall_clock_limit_s;
      if (!(limit > 0.0 && limit <= 1e9)) {  // the range run.wall_clock_limit accepts
        std::cerr << "shotdyn: error: option '--wall-clock-limit': expected a number in (0, 1e9] [s], got " << limit
                  << "\n";
        return kExitBadInput;
      }
      spec.solver.max_wall_time_s = limit;
    }
    spec.solver.interrupt = options.interrupt;
  } catch (const InputError& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::unique_ptr<ShotModel> model;
  std::unique_ptr<AffineSensitivity> sensitivity;
  try {
    model = std::make_unique<ShotModel>(spec);
    // A solver that cannot take the case (an ODE-form solver given constraint multipliers)
    // refuses it here, before anything is written.
    if (const std::string refusal = CaseSolverRefusal(spec, *model); !refusal.empty()) {
      std::cerr << "shotdyn: error: " << refusal << "\n";
      return kExitBadInput;
    }
    if (options.require_sensitivity && spec.sensitivity.params.empty())
      throw InputError(spec.source, "sensitivity.params", 0,
                       "at least one key to differentiate: --param KEY or a [sensitivity] table with params = [...]");
    if (!spec.sensitivity.params.empty()) sensitivity = MakeRunSensitivity(spec, *model, case_text, options);
  } catch (const NotAffineError& e) {
    std::cerr << "shotdyn: error: " << spec.source << ": sensitivity key '" << e.key() << "': " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "shotdyn: error: " << spec.source << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  const fs::path out_path = options.output_dir ? fs::path(*options.output_dir) : fs::path("out") / DefaultOutputName(options);
  try {
    std::unique_ptr<Solver> solver;
    std::unique_ptr<SensitivityOutputs> sensitivity_outputs;
    SensitivityStatistics sensitivity_statistics;
    std::vector<std::span<const double>> s_now, sp_now;  // s_i, s'_i at the output being observed
    if (sensitivity) {
      auto ida = std::make_unique<IdaSolver>(IdaLinearSolverKind::kKlu, spec.solver);
      ida->RequestSensitivities({sensitivity.get(),
                                 [&](double, std::span<const std::span<const double>> s,
                                     std::span<const std::span<const double>> sp) {
                                   s_now.assign(s.begin(), s.end());
                                   sp_now.assign(sp.begin(), sp.end());
                                 },
                                 spec.sensitivity.error_test, options.sensitivity_tolerance_factor,
                                 &sensitivity_statistics, options.sensitivity_corrector == "simultaneous"});
      solver = std::move(ida);
      sensitivity_outputs =
          std::make_unique<SensitivityOutputs>(*model, *sensitivity, CaseHistoryNodes(spec, *model));
    } else {
      solver = CreateSolver(spec.run.solver, spec.solver);
    }
    if (!options.quiet)
      std::cerr << "shotdyn: running '" << (spec.title.empty() ? spec.source : spec.title) << "': "
                << model->NodeCount() << " nodes, DAE size " << model->Size() << ", t_end " << spec.run.t_end_s
                << " s, solver " << spec.run.solver << "\n";
    RunProgress progress(!options.quiet, spec.run.t_end_s);  // stderr, only on a terminal
    CaseRunOptions run_options;
    run_options.output_dir = out_path;
    run_options.case_text = case_text;
    run_options.on_output = [&](double t) { progress.Observe(t); };
    run_options.wall_start = wall_start;
    if (sensitivity_outputs) {
      run_options.observe = [&](double t, std::span<const double> y, std::span<const double> yp) {
        sensitivity_outputs->Observe(t, y, yp, s_now, sp_now);
      };
      run_options.finish = [&](const std::function<fs::path(const std::string&)>& path) {
        return sensitivity_outputs->Finish(
            path, SensitivitySolverJson(spec, options, sensitivity_statistics));
      };
    }
    const CaseRun run = RunCase(spec, *model, *solver, run_options);
    progress.Finish();
    const SolverSummary& summary = run.summary;

    const RunResults& r = run.results;
    const char* outcome = summary.Succeeded()                                          ? "finished"
                          : summary.reason == TerminationReason::kWallClockLimit ? "STOPPED at the wall-clock limit"
                          : summary.reason == TerminationReason::kInterrupted    ? "INTERRUPTED"
                                                                                 : "FAILED";
    std::printf("shotdyn: %s after %.6g s simulated (%ld steps, %.3g s wall)\n", outcome, summary.t_reached_s,
                summary.steps, summary.wall_time_s);
    for (const NodeResult& n : r.nodes)
      std::printf("  %-22s max radial offset %.6g mm\n", n.label.c_str(), 1e3 * n.max_radial_offset_m);
    if (!model->GetBore())
      std::printf("  spin rate (reference node): initial %.6g, final %.6g, min %.6g rad/s\n", r.spin_rate_initial_rad_s,
                  r.spin_rate_final_rad_s, r.spin_rate_min_rad_s);
    const bool damped = std::any_of(spec.parts.begin(), spec.parts.end(), [](const PartSpec& p) {
      return p.damping.nodal_linear_per_s > 0 || p.damping.nodal_angular_per_s > 0 || p.damping.stiffness_proportional_s > 0;
    });
    const bool work_done = !spec.drives.empty() || !spec.forces.empty() || damped;
    if (model->GetBore())  // a firing: the gas does the work, an energy balance says nothing here
      std::printf("  quaternion drift max %.3g\n", r.max_quaternion_drift);
    else
      std::printf("  energy change max %.3g (relative%s), quaternion drift max %.3g\n", r.max_energy_error_rel,
                  work_done ? "; drives, loads or damping do work" : "; conserved by the model", r.max_quaternion_drift);
    if (const EnergyAuditResults& a = r.energy_audit; a.enabled) {
      const EnergyBalance& b = a.has_exit ? a.at_exit : a.final;
      std::printf("  energy audit %s (t = %.6g s): kinetic %.6g J, strain %.6g J\n", a.has_exit ? "at exit" : "at the end",
                  b.t_s, b.kinetic_j, b.strain_j);
      for (size_t i = 0; i < a.term_names.size(); ++i)
        std::printf("    %s %-34s %.6g J\n", a.in_balance[i] ? "work    " : "(inside)", a.term_names[i].c_str(), b.work_j[i]);
      std::printf("    balance residual %.3g J = %.3g of the work done (max over the run %.3g of the total work)\n", b.residual_j,
                  b.residual_rel, a.max_residual_rel);
    } else if (model->GetBore()) {
      std::printf("  energy audit off (output.energy_audit = true turns it on)\n");
    }
    PrintLaunch(*model, r);
    if (sensitivity_outputs) PrintSensitivityLine(*sensitivity, *sensitivity_outputs, sensitivity_statistics);
    std::printf("shotdyn: outputs written to %s (summary.json, history.csv, launch.csv%s, snapshots/%s)%s\n",
                out_path.string().c_str(), spec.output.energy_audit ? ", energy.csv" : "",
                spec.output.paraview ? ", paraview/run.pvd" : "",
                summary.Succeeded() ? "" : "; incomplete: they end at the time reached");
    std::fflush(stdout);  // before the stderr line, so the two read in order when merged
    switch (summary.reason) {
      case TerminationReason::kSuccess: return kExitOk;
      case TerminationReason::kWallClockLimit:
        std::cerr << "shotdyn: " << summary.message << " (of t_end = " << spec.run.t_end_s << " s)\n";
        return kExitWallClockLimit;
      case TerminationReason::kInterrupted: {
        const int signal_number = options.interrupt_signal != nullptr ? options.interrupt_signal() : 0;
        std::cerr << "shotdyn: " << summary.message << " (of t_end = " << spec.run.t_end_s << " s)"
                  << (signal_number == SIGINT    ? " by SIGINT"
                      : signal_number == SIGTERM ? " by SIGTERM"
                                                 : "")
                  << "\n";
        return kExitSignalBase + (signal_number != 0 ? signal_number : SIGINT);
      }
      default:
        std::cerr << "shotdyn: error: integration failed at t = " << summary.t_reached_s << " s of "
                  << spec.run.t_end_s << " s: " << summary.message << "\n";
        return kExitSolverFailure;
    }
  } catch (const std::exception& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace shotdyn
