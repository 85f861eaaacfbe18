#include "apps/shotdyn/converge_command.h"

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "apps/shotdyn/child_runs.h"
#include "apps/shotdyn/converge_analysis.h"
#include "apps/shotdyn/converge_outputs.h"
#include "apps/shotdyn/converge_plan.h"
#include "apps/shotdyn/progress.h"
#include "apps/shotdyn/run_command.h"
#include "lib/io/output_dir.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

// Runs every job of the plan as a `shotdyn run` child writing under `staging`, on the
// workers, costliest first; passes a stop request on to the running children. Returns the
// number of workers.
int RunJobs(const ConvergeCommandOptions& options, std::vector<ConvergeJob>& jobs, const fs::path& staging,
            ProgressLine& progress, double started) {
  const fs::path logs = staging / "logs";
  fs::create_directories(logs);
  const int workers_wanted = options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  const int workers = std::max(1, std::min(workers_wanted, static_cast<int>(jobs.size())));
  // Costliest first (the finest mesh and its tolerance run), so the workers finish together.
  std::vector<size_t> order(jobs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    auto cost = [&](const ConvergeJob& j) { return 2 * j.level + (j.tolerance ? 1 : 0); };
    return cost(jobs[a]) > cost(jobs[b]);
  });
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  RunningChildren children(options.interrupt);
  auto stop_requested = [&] { return options.interrupt != nullptr && options.interrupt->load(); };
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < order.size();) {
      ConvergeJob& job = jobs[order[k]];
      job.outcome = RunCaseChild(children, options.program, options.case_path, job.overrides, staging / job.name,
                                 logs / (job.name + ".log"), stop_requested);
      std::lock_guard lock(progress_mutex);
      ++done;
      progress.Show("converge: " + std::to_string(done) + "/" + std::to_string(jobs.size()) + " runs done, " +
                        FormatDuration(progress.Elapsed_s() - started) + " elapsed",
                    static_cast<size_t>(done) == jobs.size());
    }
  };
  const StopRelay relay(children, options.interrupt, options.interrupt_count, [&](bool kill, size_t n) {
    std::lock_guard lock(progress_mutex);
    progress.Clear();
    if (!options.quiet)
      std::fprintf(stderr, kill ? "shotdyn: converge: second stop request: killing %zu running run%s\n"
                                : "shotdyn: converge: stopping: %zu running run%s asked to stop; nothing is written\n",
                   n, n == 1 ? "" : "s");
  });
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return workers;
}

// What each run gave: a run whose shot never left the bore has failed (it has no launch
// values). Returns whether every run is ok.
bool CheckShotExited(std::vector<ConvergeJob>& jobs) {
  bool all_ok = true;
  for (ConvergeJob& job : jobs) {
    if (job.outcome.status == "ok" &&
        !(job.outcome.summary && job.outcome.summary->value(nlohmann::json::json_pointer("/launch/shot_exited"), false))) {
      job.outcome.status = "failed";
      job.outcome.message = "the shot did not leave the bore by run.t_end";
    }
    all_ok = all_ok && job.outcome.status == "ok";
  }
  return all_ok;
}

}  // namespace

int ConvergeCommand(const ConvergeCommandOptions& options) {
  ConvergePlan plan;
  try {
    plan = PlanConvergeStudy(options);
  } catch (const InputError& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  // The whole study is staged and committed at once: the children write inside the staging
  // folder, so an interrupted study leaves no half-written DIR.
  const fs::path final_dir = options.output_dir ? fs::path(*options.output_dir)
                                                : fs::path("out") / ((options.case_path ? fs::path(*options.case_path).stem().string()
                                                                                        : std::string("default")) +
                                                                     "_converge");
  try {
    OutputDirectory out(final_dir);
    ProgressLine progress(!options.quiet);
    const double started = progress.Elapsed_s();
    ConvergeRunsDone done;
    done.workers = RunJobs(options, plan.jobs, out.staging_path(), progress, started);
    progress.Clear();
    done.wall_s = progress.Elapsed_s() - started;
    if (options.interrupt != nullptr && options.interrupt->load()) {
      const int signal_number = options.interrupt_signal != nullptr ? options.interrupt_signal() : 0;
      std::fprintf(stderr, "shotdyn: converge: interrupted; nothing written to %s\n", final_dir.string().c_str());
      return kExitSignalBase + (signal_number != 0 ? signal_number : SIGINT);
    }
    done.all_ok = CheckShotExited(plan.jobs);
    const ConvergeAnalysis analysis = AnalyseConvergeStudy(options, plan);
    WriteTextFileAtomically(out.Path("converge.csv"), ConvergeCsv(plan, analysis));
    WriteTextFileAtomically(out.Path("summary.json"), ConvergeSummary(options, plan, analysis, done).dump(2) + "\n");
    out.Commit();
    PrintConvergeReport(options, plan, analysis, done, final_dir);
    return done.all_ok ? kExitOk : kExitSolverFailure;
  } catch (const std::exception& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace shotdyn
