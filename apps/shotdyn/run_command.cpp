#include "apps/shotdyn/run_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/default_case.h"
#include "apps/shotdyn/launch_report.h"
#include "apps/shotdyn/progress.h"
#include "lib/io/case_reader.h"
#include "lib/io/output_dir.h"
#include "models/output/recorder.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<double> OutputTimes(const CaseSpec& spec) {
  const double t_end = spec.run.t_end_s;
  const double dt = spec.output.interval_s > 0 ? spec.output.interval_s : t_end / 1000.0;
  const long n = std::max(1L, static_cast<long>(std::ceil(t_end / dt - 1e-9)));
  std::vector<double> times;
  for (long i = 1; i <= n; ++i) times.push_back(std::min(t_end, static_cast<double>(i) * dt));
  for (double t : spec.output.snapshot_times_s)
    if (t > 0) times.push_back(t);
  std::sort(times.begin(), times.end());
  std::vector<double> unique;
  for (double t : times)
    if (unique.empty() || t - unique.back() > 1e-12 * std::max(1.0, t)) unique.push_back(t);
  return unique;
}

std::vector<int> HistoryNodes(const CaseSpec& spec, const ShotModel& model) {
  std::vector<int> nodes;
  for (const NodeRef& r : spec.output.history_nodes) nodes.push_back(model.ResolveNode(r));
  if (nodes.empty())
    for (size_t p = 0; p < model.Parts().size(); ++p) {
      const int n = model.Parts()[p].NodeCount();
      for (int i : {0, (n - 1) / 2, n - 1}) nodes.push_back(model.GlobalNode(static_cast<int>(p), i));
    }
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

json SummaryJson(const SolverSummary& s) {
  return {{"solver", s.solver},
          {"status", ToString(s.reason)},
          {"message", s.message},
          {"t_reached_s", s.t_reached_s},
          {"steps", s.steps},
          {"residual_evaluations", s.residual_evaluations},
          {"jacobian_evaluations", s.jacobian_evaluations},
          {"linear_setups", s.linear_setups},
          {"newton_iterations", s.newton_iterations},
          {"error_test_failures", s.error_test_failures},
          {"convergence_failures", s.convergence_failures},
          {"order_last", s.order_last},
          {"step_last_s", s.step_last_s}};
}

/// The outcome in one word for scripts; `complete` is true only for "complete".
const char* RunStatus(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kSuccess: return "complete";
    case TerminationReason::kWallClockLimit: return "wall_clock_limit";
    case TerminationReason::kInterrupted: return "interrupted";
    default: return "solver_failure";
  }
}

json InputsJson(const CaseSpec& spec, const ShotModel& model) {
  json parts = json::array();
  for (size_t i = 0; i < model.Parts().size(); ++i) {
    const PartMesh& p = model.Parts()[i];
    const PartSpec& ps = spec.parts[i];
    parts.push_back({{"name", p.name},
                     {"elements", p.ElementCount()},
                     {"length_m", p.length_m},
                     {"mass_kg", p.TotalMass_kg()},
                     {"E_pa", ps.material.youngs_modulus_pa},
                     {"G_pa", ps.material.shear_modulus_pa},
                     {"rho_kg_m3", ps.material.density_kg_m3}});
  }
  const SolverOptions& o = spec.solver;
  return {{"source", spec.source},
          {"title", spec.title},
          {"t_end_s", spec.run.t_end_s},
          {"solver", spec.run.solver},
          {"solver_options",
           {{"rtol", o.rtol},
            {"atol_position_m", o.atol_position_m},
            {"atol_velocity_m_s", o.atol_velocity_m_s},
            {"atol_orientation", o.atol_orientation},
            {"atol_angular_velocity_rad_s", o.atol_angular_velocity_rad_s},
            {"max_order", o.max_order},
            {"max_steps", o.max_steps},
            {"max_wall_time_s", o.max_wall_time_s}}},
          {"initial_spin_rate_rad_s", spec.initial.spin_rate_rad_s},
          {"parts", parts},
          {"pins", spec.pins.size()},
          {"spin_drives", spec.drives.size()},
          {"dae_size", model.Size()},
          {"multipliers", model.MultiplierCount()},
          {"jacobian_nonzeros", model.JacobianPattern().NonZeros()}};
}

json ResultsJson(const RunResults& r) {
  json nodes = json::array();
  for (const NodeResult& n : r.nodes)
    nodes.push_back({{"node", n.label},
                     {"max_radial_offset_m", n.max_radial_offset_m},
                     {"final_y_m", n.final_y_m},
                     {"final_z_m", n.final_z_m}});
  return {{"t_final_s", r.t_final_s},
          {"outputs", r.outputs},
          {"energy_initial_j", r.initial.TotalEnergy_j()},
          {"energy_final_j", r.final.TotalEnergy_j()},
          {"max_energy_error_rel", r.max_energy_error_rel},
          {"angular_momentum_x_initial", r.initial.angular_momentum_G(0)},
          {"angular_momentum_x_final", r.final.angular_momentum_G(0)},
          {"max_angular_momentum_x_error_rel", r.max_angular_momentum_x_error_rel},
          {"max_linear_momentum_error", r.max_linear_momentum_error},
          {"max_quaternion_drift", r.max_quaternion_drift},
          {"spin_rate_initial_rad_s", r.spin_rate_initial_rad_s},
          {"spin_rate_final_rad_s", r.spin_rate_final_rad_s},
          {"spin_rate_min_rad_s", r.spin_rate_min_rad_s},
          {"spin_rate_max_rad_s", r.spin_rate_max_rad_s},
          {"nodes", nodes}};
}

std::string DefaultOutputName(const RunCommandOptions& o) {
  if (!o.case_path) return "default";
  return fs::path(*o.case_path).stem().string();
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
    if (options.case_path) {
      spec = ReadCaseFile(*options.case_path, names, overrides);
      std::ifstream in(*options.case_path);
      std::stringstream ss;
      ss << in.rdbuf();
      case_text = ss.str();
    } else {
      case_text = std::string(DefaultCaseToml());
      spec = ReadCaseString(case_text, "<built-in default>", names, overrides);
    }
    if (!overrides.empty()) case_text = ApplyOverridesToText(case_text, spec.source, overrides);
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
  try {
    model = std::make_unique<ShotModel>(spec);
    // A solver that cannot take the case (an ODE-form solver given constraint multipliers)
    // refuses it here, before anything is written.
    if (const std::string why = CreateSolver(spec.run.solver, spec.solver)->Refusal(*model); !why.empty()) {
      std::cerr << "shotdyn: error: " << spec.source << ": solver '" << spec.run.solver << "' cannot take this case: "
                << why
                << (why.find("algebraic") != std::string::npos
                        ? " (multipliers come from pins with method = \"constraint\" and from spin drives;"
                          " pins with method = \"penalty\" add none)"
                        : "")
                << "\n";
      return kExitBadInput;
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "shotdyn: error: " << spec.source << ": " << e.what() << "\n";
    return kExitBadInput;
  }

  const fs::path out_path = options.output_dir ? fs::path(*options.output_dir) : fs::path("out") / DefaultOutputName(options);
  try {
    OutputDirectory out(out_path);
    RecorderOptions ro;
    ro.history_nodes = HistoryNodes(spec, *model);
    ro.snapshot_times_s = spec.output.snapshot_times_s;
    ro.history_csv = out.Path("history.csv");
    ro.snapshot_dir = out.Path("snapshots");
    ro.launch_csv = out.Path("launch.csv");
    ro.stop_at_shot_exit = spec.run.stop_at_shot_exit;
    ro.after_exit_s = spec.run.after_exit_s;
    fs::create_directories(ro.snapshot_dir);
    if (spec.output.paraview) {
      ro.paraview_dir = out.Path("paraview");
      fs::create_directories(ro.paraview_dir);
    }
    Recorder recorder(*model, ro);

    std::vector<double> y0(static_cast<size_t>(model->Size())), yp0(y0.size());
    model->InitialState(0.0, y0, yp0);
    const std::vector<double> times = OutputTimes(spec);
    auto solver = CreateSolver(spec.run.solver, spec.solver);
    if (!options.quiet)
      std::cerr << "shotdyn: running '" << (spec.title.empty() ? spec.source : spec.title) << "': "
                << model->NodeCount() << " nodes, DAE size " << model->Size() << ", t_end " << spec.run.t_end_s
                << " s, solver " << spec.run.solver << "\n";
    RunProgress progress(!options.quiet, spec.run.t_end_s);  // stderr, only on a terminal
    SolverSummary summary =
        solver->Solve(*model, 0.0, y0, yp0, times, [&](double t, std::span<const double> y, std::span<const double> yp) {
          recorder.Observe(t, y, yp);
          progress.Observe(t);
          return !recorder.Done();
        });
    progress.Finish();
    if (summary.reason == TerminationReason::kStoppedByObserver && recorder.Done()) {
      summary.reason = TerminationReason::kSuccess;  // the shot has left the bore: the run is complete
      summary.message = "stopped after shot exit at t = " + std::to_string(recorder.Results().at_exit.t_s) + " s";
    }
    recorder.Close();

    json doc;
    doc["shotdyn_version"] = "0.1.0";
    doc["complete"] = summary.Succeeded();
    doc["status"] = RunStatus(summary.reason);
    doc["reason"] = summary.Succeeded() ? std::string() : summary.message;
    doc["t_reached_s"] = summary.t_reached_s;
    doc["t_end_s"] = spec.run.t_end_s;
    doc["inputs"] = InputsJson(spec, *model);
    doc["solver_summary"] = SummaryJson(summary);
    doc["results"] = ResultsJson(recorder.Results());
    doc["launch"] = LaunchJson(*model, recorder.Results());
    // Everything that differs between two runs of the same case is here and only here.
    doc["timing"] = {{"solver_wall_time_s", summary.wall_time_s},
                     {"total_wall_time_s",
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()}};
    {
      std::ofstream f(out.Path("summary.json"));
      f << doc.dump(2) << "\n";
      if (!f) throw std::runtime_error("cannot write " + out.Path("summary.json").string());
    }
    {
      std::ofstream f(out.Path("case.toml"));
      f << case_text;
    }
    out.Commit();

    const RunResults& r = recorder.Results();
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
    PrintLaunch(*model, r);
    std::printf("shotdyn: outputs written to %s (summary.json, history.csv, launch.csv, snapshots/%s)%s\n",
                out_path.string().c_str(), spec.output.paraview ? ", paraview/run.pvd" : "",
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
