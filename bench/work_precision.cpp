// Work-precision benchmark: for one case, the error of end-state quantities against a
// tight-tolerance IDA + KLU reference, against wall time, for every solver over a sweep of
// tolerances (of fixed steps for genalpha). Writes work_precision.csv and, with Debian's
// python3-matplotlib, work_precision.png.
//
//   build/bench/work_precision [--case FILE] [--elements N] [--t-end S] [--out DIR]
//                              [--solvers a,b,...] [--constraint-pins] [--genalpha-rtol R] [--max-order Q]
//                              [--no-plot]
//
// Defaults: the whirl rod (cases/whirl_rod_free.toml) with its pins as penalties so the
// ODE-form solvers can take it, 50 elements, t_end = 0.01 s, all solvers, out/bench/.
// For a fired round (a case with a bore, e.g. --case cases/apfsds_120mm.toml --t-end 5.6e-3,
// past shot exit) the quantities are the launch pitch rate, yaw rate and bounce velocities.
// The reference is IDA + KLU at rtol 1e-10 (order ≤ 5); its own error is estimated by a
// second reference at rtol 1e-11 and printed and written as the row "reference-check".

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_support.h"

namespace shotdyn::bench {
namespace {

struct Sweep {
  std::string solver;
  std::vector<double> values;  // rtol, or the step for genalpha
};

std::vector<Sweep> Sweeps(const std::vector<std::string>& solvers, bool fired) {
  std::vector<Sweep> sweeps;
  for (const auto& s : solvers) {
    if (s == "genalpha" && fired) {
      // In the bore the band contact sets the scale: IDA's own steps there are ~1.3 µs.
      sweeps.push_back({s, {4e-6, 2e-6, 1e-6, 5e-7, 2.5e-7}});
    } else if (s == "genalpha") {
      sweeps.push_back({s, {2e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5}});
    } else if (s == "arkode-dopri5") {
      // Stability-bound: the step hardly depends on rtol (measured ~2e-7 s at 50 elements).
      sweeps.push_back({s, {1e-4, 1e-6, 1e-8}});
    } else {
      sweeps.push_back({s, {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}});
    }
  }
  return sweeps;
}

int Main(int argc, char** argv) {
  const std::string source = SHOTDYN_SOURCE_DIR;
  const std::string case_path = Arg(argc, argv, "--case", source + "/cases/whirl_rod_free.toml");
  const int elements = std::stoi(Arg(argc, argv, "--elements", "50"));
  const double t_end = std::stod(Arg(argc, argv, "--t-end", "0.01"));
  const std::filesystem::path out = Arg(argc, argv, "--out", "out/bench");
  const bool penalty = !Flag(argc, argv, "--constraint-pins");
  std::vector<std::string> solvers = Split(Arg(argc, argv, "--solvers", ""));
  // genalpha's Newton tolerance: its steps are fixed, so rtol only sets how far Newton goes.
  const double genalpha_rtol = std::stod(Arg(argc, argv, "--genalpha-rtol", "1e-10"));
  if (solvers.empty()) solvers = SolverNames();
  std::filesystem::create_directories(out);

  CaseSpec spec = LoadCase(case_path, elements, penalty, t_end);
  // --max-order Q: the largest BDF order of the IDA / CVODE runs (the reference keeps 5).
  if (const std::string q = Arg(argc, argv, "--max-order", ""); !q.empty()) spec.solver.max_order = std::stoi(q);
  const ShotModel model(spec);
  const std::vector<EndQuantity> quantities = QuantitiesFor(spec);
  std::fprintf(stderr, "work_precision: %s, %d elements, %s pins, %d unknowns (%d multipliers), t_end %g s\n",
               case_path.c_str(), spec.parts.front().elements, penalty ? "penalty" : "constraint", model.Size(),
               model.MultiplierCount(), t_end);

  SolverOptions reference_options = WithRtol(spec.solver, 1e-10);
  reference_options.max_order = 5;
  const RunResult reference = RunToEnd(model, t_end, "ida-klu", reference_options);
  const RunResult check = RunToEnd(model, t_end, "ida-klu", WithRtol(reference_options, 1e-11));
  if (!reference.summary.Succeeded() || !check.summary.Succeeded()) {
    std::fprintf(stderr, "reference failed: %s / %s\n", reference.summary.message.c_str(), check.summary.message.c_str());
    return 1;
  }
  std::vector<double> ref_values;
  for (const auto& q : quantities) ref_values.push_back(q.value(model, reference.y_end));
  // Each error is relative to the reference magnitude of its kind (bench_support.h
  // ErrorScales): the transverse speed for the velocity components, the orbit radius for the
  // radius; the transverse angular rate for the launch rates, the bounce speed for the
  // bounce velocities.
  const std::vector<double> scales = ErrorScales(quantities, ref_values);

  std::ofstream csv(out / "work_precision.csv");
  csv << "solver,parameter,wall_time_s,steps,residual_evaluations,jacobian_evaluations,linear_setups,status";
  for (const auto& q : quantities) csv << ",error_" << q.name;
  csv << ",max_error\n";
  const auto write_row = [&](const std::string& solver, double parameter, const RunResult& run) {
    std::vector<double> errors;
    double worst = run.y_end.empty() ? NAN : 0.0;
    for (size_t k = 0; k < quantities.size(); ++k) {
      const double e = run.y_end.empty() ? NAN : std::abs(quantities[k].value(model, run.y_end) - ref_values[k]) / scales[k];
      errors.push_back(e);
      if (!run.y_end.empty()) worst = std::max(worst, e);
    }
    const SolverSummary& s = run.summary;
    csv << solver << ',' << parameter << ',' << s.wall_time_s << ',' << s.steps << ',' << s.residual_evaluations << ','
        << s.jacobian_evaluations << ',' << s.linear_setups << ',' << (s.Succeeded() ? "ok" : "failed");
    for (double e : errors) csv << ',' << e;
    csv << ',' << worst << '\n';
    csv.flush();
    std::fprintf(stderr, "  %-14s %-9.3g wall %8.3f s  steps %8ld  max rel error %.3e  %s\n", solver.c_str(), parameter,
                 s.wall_time_s, s.steps, worst, s.Succeeded() ? "" : s.message.c_str());
  };
  write_row("reference-check", 1e-11, check);

  for (const Sweep& sweep : Sweeps(solvers, spec.bore.present)) {
    for (double value : sweep.values) {
      SolverOptions options = spec.solver;
      if (sweep.solver == "genalpha") {
        options = WithRtol(spec.solver, genalpha_rtol);  // Newton only; accuracy is set by the step
        options.fixed_step_s = value;
      } else {
        options = WithRtol(spec.solver, value);
      }
      // No run is allowed more than 120 s: a stability-bound explicit run on a fine mesh is
      // reported as stopped at the wall-clock limit, not waited for.
      options.max_wall_time_s = 120.0;
      write_row(sweep.solver, value, RunToEnd(model, t_end, sweep.solver, options));
    }
  }
  csv.close();
  std::fprintf(stderr, "work_precision: wrote %s\n", (out / "work_precision.csv").c_str());
  if (!Flag(argc, argv, "--no-plot"))
    Plot(source + "/bench/plot_work_precision.py", (out / "work_precision.csv").string() + " " +
                                                       (out / "work_precision.png").string() + " \"" +
                                                       std::to_string(spec.parts.front().elements) + " elements, t_end " +
                                                       std::to_string(t_end) + " s\"");
  return 0;
}

}  // namespace
}  // namespace shotdyn::bench

int main(int argc, char** argv) {
  try {
    const char* usage =
        "usage: work_precision [--case FILE] [--elements N] [--t-end S] [--out DIR] [--solvers a,b,...]\n"
        "                      [--constraint-pins] [--genalpha-rtol R] [--max-order Q] [--no-plot]\n"
        "(see the comment at the top of bench/work_precision.cpp for what each does)\n";
    if (!shotdyn::bench::CheckArgs(argc, argv, usage,
                                   {"--case", "--elements", "--t-end", "--out", "--solvers", "--genalpha-rtol", "--max-order"},
                                   {"--constraint-pins", "--no-plot"}))
      return 0;
    return shotdyn::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "work_precision: %s\n", e.what());
    return 1;
  }
}
