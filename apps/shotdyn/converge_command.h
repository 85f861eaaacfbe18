#pragma once
// `shotdyn converge [CASE] [--levels N] [--factor F] [-j N] [-o DIR] [--set KEY=VALUE]...
// [--solver NAME] [--ensemble M --perturb KEY=REL... [--seed S]] [--quiet]`: a mesh-convergence study of a fired case (docs/workflows.md).
// Level k runs the case with every flexible part's `elements` × F^k (rounded), each as its
// own `shotdyn run` child (apps/shotdyn/child_runs.h) on N workers, plus one run at the
// finest mesh with rtol and every atol / 100 to separate the time-integration error. Per
// launch parameter at shot exit it reports the observed order, the Richardson value and
// the GCI (lib/analysis/grid_convergence.h), and writes DIR/converge.csv, DIR/summary.json
// and each run's outputs under DIR/level_K/ and DIR/tolerance/, all committed at once.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

struct ConvergeCommandOptions {
  std::optional<std::string> case_path;   ///< none = the built-in default case
  std::optional<std::string> output_dir;  ///< none = out/<case stem>_converge
  int levels = 3;                         ///< meshes, ≥ 3
  double factor = 2.0;                    ///< refinement factor per level, ≥ 1.2
  int jobs = 0;                           ///< runs at a time; 0 = the machine's cores
  std::vector<std::string> overrides;     ///< --set key=value, applied to every run
  std::optional<std::string> solver;      ///< --solver: run.solver for every run
  /// Ensemble (issue 11 item 6): each run `ensemble` times, member m with every `perturb`
  /// key (KEY=REL) set to its case value × (1 + REL·u), u uniform in [−1, 1) drawn from a
  /// 64-bit Mersenne twister seeded by (seed, m), the same u at every level; the analysis
  /// is applied to the members' mean, and their spread reported.
  int ensemble = 1;
  std::vector<std::string> perturb;
  unsigned long long seed = 1;
  bool quiet = false;
  std::string program;                    ///< the shotdyn executable to run each level with
  /// Stop request (normally InterruptFlag()): no new run starts, running ones get SIGTERM
  /// (a second signal, counted by interrupt_count, SIGKILL); nothing is then written.
  const std::atomic<bool>* interrupt = nullptr;
  int (*interrupt_count)() = nullptr;
  int (*interrupt_signal)() = nullptr;    ///< the first signal, for the exit code (130 if null)
};

/// Returns the exit code: 0 every run complete (whatever the convergence verdicts), 2 bad
/// input (nothing run or written), 3 a run failed or the shot did not leave the bore in it
/// (the folder is still written, with the runs' status), 128 + signal when interrupted
/// (nothing written).
[[nodiscard]] int ConvergeCommand(const ConvergeCommandOptions& options);

}  // namespace shotdyn
