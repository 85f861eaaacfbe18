#include "apps/shotdyn/sweep_command.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/child_runs.h"
#include "apps/shotdyn/progress.h"
#include "apps/shotdyn/run_command.h"
#include "apps/shotdyn/sweep_comm.h"
#include "lib/io/case_reader.h"
#include "lib/io/number_text.h"
#include "lib/io/sweep_spec.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Summary results copied into sweep.csv, as (column, JSON pointer into summary.json).
const std::vector<std::pair<std::string, std::string>> kResultColumns = {
    {"shot_exited", "/launch/shot_exited"},
    {"t_exit_s", "/launch/at_exit/t_s"},
    {"travel_m", "/launch/at_exit/travel_m"},
    {"axial_velocity_m_s", "/launch/at_exit/axial_velocity_m_s"},
    {"pitch_rad", "/launch/at_exit/pitch_rad"},
    {"yaw_rad", "/launch/at_exit/yaw_rad"},
    {"pitch_rate_rad_s", "/launch/at_exit/pitch_rate_rad_s"},
    {"yaw_rate_rad_s", "/launch/at_exit/yaw_rate_rad_s"},
    {"pitch_axis_rate_rad_s", "/launch/at_exit/pitch_axis_rate_rad_s"},
    {"yaw_axis_rate_rad_s", "/launch/at_exit/yaw_axis_rate_rad_s"},
    {"bounce_y_m", "/launch/at_exit/bounce_y_m"},
    {"bounce_z_m", "/launch/at_exit/bounce_z_m"},
    {"bounce_velocity_y_m_s", "/launch/at_exit/bounce_velocity_y_m_s"},
    {"bounce_velocity_z_m_s", "/launch/at_exit/bounce_velocity_z_m_s"},
    {"spin_rate_rad_s", "/launch/at_exit/spin_rate_rad_s"},
    {"bend_at_exit_m", "/launch/at_exit/bend_m"},
    {"max_bend_in_bore_m", "/launch/max_bend_in_bore_m"},
    {"t_reached_s", "/solver_summary/t_reached_s"},
    {"steps", "/solver_summary/steps"},
    {"residual_evaluations", "/solver_summary/residual_evaluations"},
    {"jacobian_evaluations", "/solver_summary/jacobian_evaluations"},
    {"newton_iterations", "/solver_summary/newton_iterations"},
    {"error_test_failures", "/solver_summary/error_test_failures"},
    {"convergence_failures", "/solver_summary/convergence_failures"},
    {"wall_time_s", "/solver_summary/wall_time_s"},
};

// A swept value for the CSV: TOML strings lose their quotes, numbers stay as written.
std::string PlainValue(const std::string& toml_value) {
  if (toml_value.size() >= 2 && toml_value.front() == '"' && toml_value.back() == '"') {
    std::string plain;
    for (size_t i = 1; i + 1 < toml_value.size(); ++i) {
      if (toml_value[i] == '\\' && i + 2 < toml_value.size()) ++i;
      plain.push_back(toml_value[i]);
    }
    return plain;
  }
  return toml_value;
}

std::string RunName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "run_%04d", index);
  return buf;
}

struct Outcome {
  std::string status;  // ok, failed, error, interrupted, not run
  std::string row;     // the CSV line without the trailing newline
  bool reused = false;
};

}  // namespace

int SweepCommand(const SweepCommandOptions& options) {
  const SweepComm* comm = SweepComm::Current();
  const int rank = comm ? comm->Rank() : 0;
  const int ranks = comm ? comm->Size() : 1;
  const bool root = rank == 0;

  SweepSpec sweep;
  try {
    sweep = ReadSweepFile(options.sweep_path);
    const auto names = SolverNames();
    for (const SweepRun& run : sweep.runs) {
      try {
        (void)ReadCaseFile(sweep.base_case, names, RunOverrides(sweep, run));
      } catch (const InputError& e) {
        std::string which;
        for (const auto& o : RunOverrides(sweep, run)) which.append(which.empty() ? "" : ", ").append(o.Text());
        throw InputError(options.sweep_path, "", 0, RunName(run.index) + " (" + which + "): " + e.what());
      }
    }
  } catch (const InputError& e) {
    if (root) std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  const fs::path out = options.output_dir ? fs::path(*options.output_dir)
                                          : fs::path("out") / fs::path(options.sweep_path).stem();
  try {
    if (root) {
      fs::create_directories(out / "logs");
      fs::copy_file(options.sweep_path, out / "sweep.toml", fs::copy_options::overwrite_existing);
    }
    if (comm) comm->Barrier();
    fs::create_directories(out / "logs");
  } catch (const std::exception& e) {
    if (root) std::cerr << "shotdyn: error: cannot create the sweep folder " << out << ": " << e.what() << "\n";
    return kExitInternalError;
  }

  std::vector<std::string> header = {"run", "status"};
  for (const auto& p : sweep.parameters) header.push_back(p.key);
  for (const auto& c : kResultColumns) header.push_back(c.first);
  header.push_back("error");

  // Static round-robin over ranks; within a rank, workers take the next run.
  std::vector<int> mine;
  for (const SweepRun& run : sweep.runs)
    if (run.index % ranks == rank) mine.push_back(run.index);
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Outcome> outcomes(sweep.runs.size());
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  int done = 0, failed = 0, reused = 0;
  ProgressLine progress(!options.quiet && root);
  const double started = progress.Elapsed_s();

  RunningChildren children(options.interrupt);
  auto stop_requested = [&] { return options.interrupt != nullptr && options.interrupt->load(); };

  auto work = [&]() {
    for (size_t k; (k = next.fetch_add(1)) < mine.size();) {
      const SweepRun& run = sweep.runs[static_cast<size_t>(mine[k])];
      const fs::path dir = out / RunName(run.index);
      Outcome o;
      const ChildRunOutcome child = RunCaseChild(children, options.program, sweep.base_case, RunOverrides(sweep, run), dir,
                                                 out / "logs" / (RunName(run.index) + ".log"), stop_requested);
      const std::optional<json>& summary = child.summary;
      o.status = child.status;
      o.reused = child.reused;
      o.row = child.status == "not run" ? "the sweep was stopped before this run started"
              : child.status == "interrupted"
                  ? "stopped by the sweep's interruption (exit code " + std::to_string(child.exit_code) + ")"
                  : child.message;
      std::string row = std::to_string(run.index);
      row.append(",").append(o.status);
      for (const CaseOverride& ov : run.overrides) row.append(",").append(CsvField(PlainValue(ov.value)));
      for (const auto& c : kResultColumns) row.append(",").append(summary ? CsvField(JsonFieldText(*summary, c.second)) : "");
      row.append(",").append(CsvField(o.row));
      o.row = row;
      std::lock_guard lock(progress_mutex);
      ++done;
      failed += o.status != "ok";
      reused += o.reused;
      const double elapsed = progress.Elapsed_s() - started;
      const int ran = done - reused;
      const double eta = ran > 0 ? elapsed / ran * static_cast<double>(mine.size() - static_cast<size_t>(done)) : -1;
      char buf[200];
      std::snprintf(buf, sizeof buf, "sweep: %d/%zu runs done%s (%d failed, %d resumed), %s elapsed, ETA %s", done,
                    mine.size(), ranks > 1 ? " on rank 0" : "", failed, reused, FormatDuration(elapsed).c_str(),
                    FormatDuration(eta).c_str());
      progress.Show(buf, static_cast<size_t>(done) == mine.size());
      outcomes[static_cast<size_t>(run.index)] = std::move(o);
    }
  };

  std::vector<std::thread> workers;
  {
    // Passes a stop request on to the running children: the first signal as SIGTERM (each
    // stops at its next step and writes its outputs), a second one as SIGKILL.
    const StopRelay relay(children, options.interrupt, options.interrupt_count, [&](bool kill, size_t n) {
      std::lock_guard lock(progress_mutex);
      progress.Clear();
      if (!options.quiet)
        std::fprintf(stderr,
                     kill ? "shotdyn: sweep: second stop request: killing %zu running run%s\n"
                          : "shotdyn: sweep: stopping: no new runs start, %zu running run%s asked to stop (again "
                            "to kill them); sweep.csv will list every run, and the same command resumes\n",
                     n, n == 1 ? "" : "s");
    });
    for (int w = 0; w < std::min<int>(jobs, static_cast<int>(mine.size())); ++w) workers.emplace_back(work);
    for (auto& t : workers) t.join();
  }
  // Read here, not in the monitor: a signal between two runs can end the workers before
  // the monitor's next poll sees it.
  const int first_signal = stop_requested() && options.interrupt_signal != nullptr ? options.interrupt_signal() : 0;
  progress.Clear();
  const double wall_s = progress.Elapsed_s() - started;

  std::vector<std::pair<int, std::string>> rows;
  for (int i : mine) {
    std::string text = outcomes[static_cast<size_t>(i)].status;
    text.append("\n").append(outcomes[static_cast<size_t>(i)].row);
    rows.emplace_back(i, std::move(text));
  }
  rows = comm ? comm->Gather(rows) : rows;
  if (!root) return comm->AnyOf(false) ? kExitSolverFailure : kExitOk;  // matches rank 0's collective below

  std::sort(rows.begin(), rows.end());
  int n_ok = 0, n_bad = 0, n_stopped = 0;
  std::ostringstream csv;
  for (size_t i = 0; i < header.size(); ++i) csv << (i ? "," : "") << CsvField(header[i]);
  csv << "\n";
  for (const auto& [index, text] : rows) {
    const size_t nl = text.find('\n');
    const std::string status = text.substr(0, nl);
    (status == "ok" ? n_ok : n_bad)++;
    n_stopped += status == "interrupted" || status == "not run";
    csv << text.substr(nl + 1) << "\n";
  }
  const fs::path csv_path = out / "sweep.csv";
  {
    const fs::path tmp = out / "sweep.csv.partial";
    std::ofstream f(tmp);
    f << csv.str();
    f.close();
    if (!f) {
      std::cerr << "shotdyn: error: cannot write " << tmp << "\n";
      (void)(comm && comm->AnyOf(true));
      return kExitInternalError;
    }
    fs::rename(tmp, csv_path);
  }
  (void)(comm ? comm->AnyOf(n_bad > 0) : false);
  std::printf("shotdyn: sweep of %zu runs: %d complete, %d failed (%d of them stopped by an interruption; %d resumed on "
              "this rank), %.3g s wall on %d rank%s x %d worker%s\n",
              sweep.runs.size(), n_ok, n_bad, n_stopped, reused, wall_s, ranks, ranks == 1 ? "" : "s", jobs,
              jobs == 1 ? "" : "s");
  std::printf("shotdyn: results in %s (one row per run), outputs in %s/run_NNNN/, logs in %s/logs/\n",
              csv_path.string().c_str(), out.string().c_str(), out.string().c_str());
  if (n_stopped > 0) {
    std::printf("shotdyn: the sweep was interrupted: run the same command again to resume it\n");
    return kExitSignalBase + (first_signal != 0 ? first_signal : SIGINT);
  }
  return n_bad > 0 ? kExitSolverFailure : kExitOk;
}

}  // namespace shotdyn
