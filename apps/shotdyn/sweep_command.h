#pragma once
// `shotdyn sweep SWEEP.toml [-j N] [-o DIR] [--ensemble M --perturb KEY=REL... [--seed S]]
// [--quiet]`: runs every variant of a base case (docs/workflows.md), each as its own
// `shotdyn run` process writing DIR/run_NNNN/, in parallel on N workers (and across MPI
// ranks when started by mpirun in a build with SHOTDYN_MPI), then writes DIR/sweep.csv: one
// row per run, the swept values and the summary results.
//
// With an ensemble (issue 11 item 6, apps/shotdyn/ensemble.h) every variant runs M times,
// member m in DIR/run_NNNN_mMMM/ with the same seeded perturbations in every variant;
// sweep.csv then has a row per member (column `member`), and DIR/ensemble.csv one row per
// variant with each result's mean, spread (sample standard deviation) and standard error
// over its complete members, which the report prints for the launch rates.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

struct SweepCommandOptions {
  std::string sweep_path;
  std::optional<std::string> output_dir;  ///< none = out/<sweep file stem>
  int jobs = 0;                           ///< workers per process; 0 = the machine's cores
  bool quiet = false;
  int ensemble = 1;                       ///< members per variant (1 = no ensemble)
  std::vector<std::string> perturb;       ///< KEY=REL, each member's key within ±REL of its value
  unsigned long long seed = 1;            ///< seed of the members' draws
  std::string program;                    ///< the shotdyn executable to run each case with
  /// Stop request (normally InterruptFlag(), with a handler that counts signals): once
  /// set, no new run starts and each running one is sent SIGTERM, so it stops at its next
  /// step and writes its outputs; null = none.
  const std::atomic<bool>* interrupt = nullptr;
  int (*interrupt_count)() = nullptr;   ///< signals received so far; a second one SIGKILLs the runs
  int (*interrupt_signal)() = nullptr;  ///< the first signal, for the exit code (130 if null)
};

/// Returns the exit code: 0 all runs complete, 3 some run failed (recorded in
/// sweep.csv), 2 bad sweep file or a run's case invalid (nothing run or written),
/// 128 + signal when interrupted (sweep.csv then holds every run: complete ones, those
/// stopped ("interrupted") and those never started ("not run"); the same command
/// resumes the sweep, skipping the complete runs).
[[nodiscard]] int SweepCommand(const SweepCommandOptions& options);

}  // namespace shotdyn
