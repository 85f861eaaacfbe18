#include "apps/shotdyn/sensitivity_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/run_command.h"
#include "lib/io/case_input.h"
#include "lib/io/input_error.h"
#include "models/output/case_run.h"
#include "models/sensitivity/case_parameters.h"
#include "models/sensitivity/launch_sensitivity.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

constexpr const char* kQuantityNames[6] = {"y_m", "z_m", "x_m", "vy_m_s", "vz_m_s", "vx_m_s"};
constexpr int kQuantityOffsets[6] = {node_offset::kPosition + 1, node_offset::kPosition + 2, node_offset::kPosition,
                                     node_offset::kVelocity + 1, node_offset::kVelocity + 2, node_offset::kVelocity};

int BadInput(const std::string& what) {
  std::cerr << "shotdyn: error: " << what << "\n";
  return kExitBadInput;
}

}  // namespace

int SensitivityCommand(const SensitivityCommandOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  CaseInput input;
  std::unique_ptr<ShotModel> model;
  std::unique_ptr<AffineSensitivity> sens;
  try {
    std::vector<CaseOverride> overrides;
    for (const std::string& o : options.overrides) overrides.push_back(ParseOverride(o));
    input = ReadCaseInputFile(options.case_path, SolverNames(), overrides);
    if (input.spec.run.solver != "ida-klu")
      throw InputError(options.case_path, "run.solver", 0,
                       "ida-klu for sensitivities (IDAS forward sensitivities with the KLU Newton matrix), got " +
                           input.spec.run.solver);
    if (options.params.empty()) throw InputError(options.case_path, "", 0, "at least one --param KEY");
    model = std::make_unique<ShotModel>(input.spec);
    sens = MakeCaseSensitivity(*model, input.text, options.case_path, SolverNames(), options.params, 0.0);
  } catch (const InputError& e) {
    return BadInput(e.what());
  } catch (const NotAffineError& e) {
    return BadInput(options.case_path + ": key '" + e.key() + "': " + e.what());
  }

  const std::vector<double> times = CaseOutputTimes(input.spec);
  const std::vector<int> nodes = CaseHistoryNodes(input.spec, *model);
  std::vector<double> y0(static_cast<size_t>(model->Size())), yp0(y0.size());
  model->InitialState(0.0, y0, yp0);
  const bool fired = model->GetBore() != nullptr;
  std::vector<double> scales;
  for (int i = 0; i < sens->ParameterCount(); ++i) scales.push_back(sens->ParameterScale(i));
  LaunchSensitivity launch(*model, scales);
  std::vector<double> y_end;
  std::vector<std::vector<double>> s_end;
  IdaSolver solver(IdaLinearSolverKind::kKlu, input.spec.solver);
  std::vector<std::span<const double>> s_now, sp_now;
  solver.RequestSensitivities({sens.get(), [&](double, std::span<const std::span<const double>> s,
                                               std::span<const std::span<const double>> sp) {
                                 s_end.assign(s.size(), {});
                                 for (size_t i = 0; i < s.size(); ++i) s_end[i].assign(s[i].begin(), s[i].end());
                                 s_now.assign(s.begin(), s.end());
                                 sp_now.assign(sp.begin(), sp.end());
                               },
                               options.error_control});
  // A fired round stops at shot exit (the launch values' sensitivities are complete then).
  const SolverSummary summary =
      solver.Solve(*model, 0.0, y0, yp0, times, [&](double t, std::span<const double> y, std::span<const double> yp) {
        y_end.assign(y.begin(), y.end());
        if (fired) launch.Observe(t, y, yp, s_now, sp_now);
        return !(fired && launch.Exited());
      });
  const bool stopped_at_exit = summary.reason == TerminationReason::kStoppedByObserver && launch.Exited();
  if (fired && !launch.Exited() && summary.Succeeded()) {
    std::cerr << "shotdyn: the shot did not leave the bore by t_end: no launch values to differentiate\n";
    return kExitSolverFailure;
  }
  if (!summary.Succeeded() && !stopped_at_exit) {
    std::cerr << "shotdyn: sensitivity run failed: " << summary.message << "\n";
    return kExitSolverFailure;
  }

  const std::filesystem::path dir =
      options.output_dir.empty()
          ? std::filesystem::path("out") / (std::filesystem::path(options.case_path).stem().string() + "_sensitivity")
          : std::filesystem::path(options.output_dir);
  std::filesystem::create_directories(dir);
  nlohmann::json rows = nlohmann::json::array();
  std::ofstream csv(dir / "sensitivity.csv");
  csv << "parameter,quantity,value,dq_dp,elasticity\n";
  for (int i = 0; i < sens->ParameterCount(); ++i) {
    const AffineParameter& p = sens->Parameter(i);
    std::vector<std::pair<std::string, std::pair<double, double>>> quantities;
    if (fired) {
      // Launch values at shot exit; "t" is the exit time (its derivative dt_exit/dp).
      for (size_t c = 0; c < launch.Columns().size(); ++c)
        quantities.push_back({launch.Columns()[c] == "t" ? "t_exit_s" : launch.Columns()[c],
                              {launch.ExitValues()[c], launch.ExitDerivatives(i)[c]}});
    } else {
      for (const int node : nodes)
        for (int k = 0; k < 6; ++k) {
          const size_t j = static_cast<size_t>(kNodeStateSize * node + kQuantityOffsets[k]);
          quantities.push_back({model->NodeLabel(node) + "." + kQuantityNames[k],
                                {y_end[j], s_end[static_cast<size_t>(i)][j]}});
        }
    }
    for (const auto& [quantity, qd] : quantities) {
        const double q = qd.first, dq = qd.second;
        const double elasticity = q != 0.0 ? p.value / q * dq : NAN;
        char line[256];
        std::snprintf(line, sizeof line, "%s,%s,%.10g,%.10g,%.10g\n", p.key.c_str(), quantity.c_str(), q, dq,
                      elasticity);
        csv << line;
        rows.push_back({{"parameter", p.key}, {"quantity", quantity}, {"value", q}, {"dq_dp", dq},
                        {"elasticity", std::isfinite(elasticity) ? nlohmann::json(elasticity) : nlohmann::json()}});
      }
  }
  nlohmann::json doc;
  doc["case"] = options.case_path;
  doc["sensitivity"] = {{"method", "IDAS forward sensitivities, staggered, ida-klu; dF/dp exact (affine keys)"},
                        {"t_s", summary.t_reached_s},
                        {"at", fired ? "shot exit (launch values, exit-time correction included)" : "t_end (history nodes)"},
                        {"note", "local derivatives: where a launch value depends roughly on a parameter (contact onsets), compare with a sweep"},
                        {"steps", summary.steps},
                        {"sensitivity_error_control", options.error_control},
                        {"sensitivity_jacobian_evaluations", sens->JacobianEvaluations()},
                        {"sensitivity_jacobian_reuses", sens->JacobianReuses()},
                        {"state_jacobian_evaluations", summary.jacobian_evaluations},
                        {"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()},
                        {"rows", rows}};
  std::ofstream(dir / "summary.json") << doc.dump(2) << "\n";
  std::cout << "shotdyn: sensitivities of " << rows.size() / static_cast<size_t>(sens->ParameterCount()) << " quantities to " << sens->ParameterCount()
            << " parameters at t = " << summary.t_reached_s << " s (" << summary.steps << " steps) written to "
            << dir.string() << "/sensitivity.csv\n";
  return kExitOk;
}

}  // namespace shotdyn
