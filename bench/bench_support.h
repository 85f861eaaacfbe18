#pragma once
// Shared pieces of the solver benchmarks (work_precision, scaling): loading and adapting a
// case, running one solver to t_end, the end-state quantities whose errors are compared,
// and small command-line / CSV helpers. Plain executables, not Google Benchmark: each run
// is a whole integration, timed by the solver's own SolverSummary::wall_time_s.

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "lib/io/case_reader.h"
#include "models/output/launch_parameters.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn::bench {

/// A case as the benchmarks run it: the file's case with its first part refined to
/// `elements` (0 = as in the file), pins turned into penalties if asked (so the ODE-form
/// solvers can take it), and t_end overridden (0 = as in the file).
inline CaseSpec LoadCase(const std::string& path, int elements, bool penalty_pins, double t_end_s) {
  CaseSpec spec = ReadCaseFile(path, SolverNames());
  if (elements > 0) spec.parts.front().elements = elements;
  if (penalty_pins)
    for (PinSpec& pin : spec.pins) pin.method = PinSpec::Method::kPenalty;
  if (t_end_s > 0.0) spec.run.t_end_s = t_end_s;
  return spec;
}

/// An end-state quantity compared against the reference: its value from the final state,
/// and the scale its error is divided by (so errors of different quantities are comparable).
/// The set is pluggable: the in-bore round adds launch pitch rate, yaw rate and bounce
/// velocity here once it exists.
struct EndQuantity {
  std::string name;
  std::function<double(const ShotModel&, std::span<const double> y)> value;
  /// Quantities of one kind share a scale: the root-sum-square of their reference values
  /// (e.g. the transverse speed for the two velocity components), so a component that
  /// happens to be near zero does not get an inflated relative error.
  int kind = 0;
};

/// Each quantity's error scale: the root-sum-square of the reference values of its kind.
inline std::vector<double> ErrorScales(const std::vector<EndQuantity>& quantities, const std::vector<double>& reference) {
  std::vector<double> scales(quantities.size(), 0.0);
  for (size_t k = 0; k < quantities.size(); ++k)
    for (size_t j = 0; j < quantities.size(); ++j)
      if (quantities[j].kind == quantities[k].kind) scales[k] += reference[j] * reference[j];
  for (double& s : scales) s = std::sqrt(s);
  return scales;
}

/// The whirl rod: the mid-span node's transverse velocity components and its orbit radius.
inline std::vector<EndQuantity> WhirlRodQuantities() {
  const auto mid = [](const ShotModel& m) {
    return static_cast<size_t>(m.GlobalNode(0, m.Parts().front().NodeCount() / 2)) * kNodeStateSize;
  };
  return {
      {"mid_vy_m_s", [mid](const ShotModel& m, std::span<const double> y) { return y[mid(m) + node_offset::kVelocity + 1]; }},
      {"mid_vz_m_s", [mid](const ShotModel& m, std::span<const double> y) { return y[mid(m) + node_offset::kVelocity + 2]; }},
      {"mid_orbit_radius_m",
       [mid](const ShotModel& m, std::span<const double> y) {
         return std::hypot(y[mid(m) + node_offset::kPosition + 1], y[mid(m) + node_offset::kPosition + 2]);
       },
       1},
  };
}

/// A fired round (a case with a bore), run past shot exit: the launch parameters of the
/// paper's section 4 from the end state (in free flight once every band has left the bore,
/// so they are the launch values): pitch rate, yaw rate and the two bounce velocities.
inline std::vector<EndQuantity> LaunchQuantities() {
  const auto launch = [](const ShotModel& m, std::span<const double> y) { return LaunchParameters(m).Compute(0.0, y, {}); };
  return {
      {"pitch_rate_rad_s", [launch](const ShotModel& m, std::span<const double> y) { return launch(m, y).pitch_rate_rad_s; }},
      {"yaw_rate_rad_s", [launch](const ShotModel& m, std::span<const double> y) { return launch(m, y).yaw_rate_rad_s; }},
      {"bounce_velocity_y_m_s",
       [launch](const ShotModel& m, std::span<const double> y) { return launch(m, y).bounce_velocity_y_m_s; }, 1},
      {"bounce_velocity_z_m_s",
       [launch](const ShotModel& m, std::span<const double> y) { return launch(m, y).bounce_velocity_z_m_s; }, 1},
  };
}

/// The quantities a case's benchmark compares: launch parameters for a fired round, the
/// mid-span motion for anything else (the whirl rod).
inline std::vector<EndQuantity> QuantitiesFor(const CaseSpec& spec) {
  return spec.bore.present ? LaunchQuantities() : WhirlRodQuantities();
}

struct RunResult {
  SolverSummary summary;
  std::vector<double> y_end;  // state at t_end (empty if the run failed before)
};

/// Integrates `model` from its initial state to t_end with one output at t_end.
inline RunResult RunToEnd(const ShotModel& model, double t_end_s, const std::string& solver,
                          const SolverOptions& options) {
  RunResult result;
  const std::vector<double> times = {t_end_s};
  auto integrator = CreateSolver(solver, options);
  if (const std::string why = integrator->Refusal(model); !why.empty())
    throw std::invalid_argument(solver + " refuses the case: " + why);
  result.summary = Simulate(model, *integrator, times, [&](double t, std::span<const double> y, auto) {
    if (t >= t_end_s) result.y_end.assign(y.begin(), y.end());
    return true;
  });
  return result;
}


/// Peak resident set size of this process [MB] (getrusage; Linux reports kB).
inline double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

/// Checks argv against the options a benchmark knows (`options` take a value, `flags` do
/// not). On --help / -h prints `usage` and returns false (the caller exits 0); an unknown
/// option or a missing value throws std::invalid_argument naming it, so that a mistyped
/// option never starts a long run with the defaults.
inline bool CheckArgs(int argc, char** argv, const std::string& usage, const std::vector<std::string>& options,
                      const std::vector<std::string>& flags) {
  auto known = [](const std::vector<std::string>& list, const std::string& a) {
    for (const auto& k : list)
      if (k == a) return true;
    return false;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(usage.c_str(), stdout);
      return false;
    }
    if (known(flags, a)) continue;
    if (!known(options, a)) throw std::invalid_argument("unknown option '" + a + "' (--help lists the options)");
    if (i + 1 >= argc) throw std::invalid_argument("option '" + a + "' needs a value");
    ++i;
  }
  return true;
}

/// "--name value" from argv, or `fallback`.
inline std::string Arg(int argc, char** argv, const std::string& name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return fallback;
}
inline bool Flag(int argc, char** argv, const std::string& name) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == name) return true;
  return false;
}
inline std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!part.empty()) parts.push_back(part);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

/// Runs `script` with Debian's python3 (which has python3-matplotlib; NOTES.md) on `args`.
inline void Plot(const std::string& script, const std::string& args) {
  const std::string command = "/usr/bin/python3 " + script + " " + args;
  if (std::system(command.c_str()) != 0) std::fprintf(stderr, "plot failed (is python3-matplotlib installed?): %s\n", command.c_str());
}

}  // namespace shotdyn::bench
