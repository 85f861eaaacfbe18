#include "apps/shotdyn/sweep_command.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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

#include "apps/shotdyn/progress.h"
#include "apps/shotdyn/run_command.h"
#include "apps/shotdyn/sweep_comm.h"
#include "lib/io/case_reader.h"
#include "lib/io/number_text.h"
#include "lib/io/sweep_spec.h"
#include "solvers/solver_factory.h"

extern char** environ;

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

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  q.push_back('"');
  return q;
}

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

std::string JsonField(const json& doc, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (!doc.contains(p)) return "";
  const json& v = doc.at(p);
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return FormatDouble(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return "";
}

std::string RunName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "run_%04d", index);
  return buf;
}

std::optional<json> ReadSummary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const std::string prefix = "shotdyn: error: ";
  if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
  return last;
}

// The `shotdyn run` processes a sweep has running, so that a stop request reaches each
// of them exactly once. Every child runs in its own process group: a Ctrl-C at the
// terminal then reaches only the sweep, which passes it on as one SIGTERM (a child that
// got both the terminal's SIGINT and the sweep's SIGTERM would be killed by the second
// before writing its outputs). A run is only started while no stop has been requested,
// checked under the same lock that SignalAll takes, so no child misses the request.
class RunningChildren {
 public:
  explicit RunningChildren(const std::atomic<bool>* stop) : stop_(stop) {}

  /// Runs `program args` with stdout and stderr to `log` and waits for it. Returns its
  /// exit code (128 + signal if a signal ended it), -1 if it could not be started, or
  /// nullopt when a stop had been requested and it was not started.
  std::optional<int> Run(const std::string& program, const std::vector<std::string>& args, const fs::path& log) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    {
      std::lock_guard lock(mutex_);
      if (stop_ != nullptr && stop_->load()) return std::nullopt;
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
      posix_spawnattr_t attributes;
      posix_spawnattr_init(&attributes);
      posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
      posix_spawnattr_setpgroup(&attributes, 0);  // a group of its own
      const int rc = posix_spawn(&pid, program.c_str(), &actions, &attributes, argv.data(), environ);
      posix_spawnattr_destroy(&attributes);
      posix_spawn_file_actions_destroy(&actions);
      if (rc != 0) return -1;
      running_.insert(pid);
    }
    int status = 0;
    int code = -1;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) code = 128 + WTERMSIG(status);
    std::lock_guard lock(mutex_);
    running_.erase(pid);
    return code;
  }

  /// Sends `signal_number` to every running child; returns how many there were.
  size_t SignalAll(int signal_number) {
    std::lock_guard lock(mutex_);
    for (pid_t pid : running_) ::kill(pid, signal_number);
    return running_.size();
  }

 private:
  const std::atomic<bool>* stop_;
  std::mutex mutex_;
  std::set<pid_t> running_;
};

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
        (void)ReadCaseFile(sweep.base_case, names, run.overrides);
      } catch (const InputError& e) {
        std::string which;
        for (const auto& o : run.overrides) which.append(which.empty() ? "" : ", ").append(o.Text());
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
      std::optional<json> summary = ReadSummary(dir);
      if (summary && summary->value("complete", false)) {
        o.reused = true;  // resumed: complete outputs from an earlier sweep
      } else {
        summary.reset();  // an unfinished earlier attempt is rerun, its values not reported
        std::vector<std::string> args = {"run", sweep.base_case, "-q", "-o", dir.string()};
        for (const CaseOverride& ov : run.overrides) {
          args.push_back("--set");
          args.push_back(ov.Text());
        }
        const fs::path log = out / "logs" / (RunName(run.index) + ".log");
        const std::optional<int> code = children.Run(options.program, args, log);
        if (!code) {
          o.status = "not run";
          o.row = "the sweep was stopped before this run started";
        } else {
          const bool stopped = stop_requested() && *code >= kExitSignalBase;
          summary = *code == kExitOk || *code == kExitSolverFailure || stopped ? ReadSummary(dir) : std::nullopt;
          // The outputs decide, as they do for resuming: a run whose complete outputs were in
          // place when the stop reached it (it was exiting) is complete.
          const bool complete = summary && summary->value("complete", false);
          if (*code != kExitOk && !complete) {
            if (stopped) {
              o.status = "interrupted";
              o.row = "stopped by the sweep's interruption (exit code " + std::to_string(*code) + ")";
            } else {
              o.status = *code == kExitSolverFailure ? "failed" : "error";
              o.row = summary ? JsonField(*summary, "/solver_summary/message") : "";
              if (o.row.empty()) o.row = LastLine(log);
              if (o.row.empty()) o.row = "shotdyn run exited with code " + std::to_string(*code);
            }
          }
        }
      }
      if (o.status.empty()) o.status = "ok";
      std::string row = std::to_string(run.index);
      row.append(",").append(o.status);
      for (const CaseOverride& ov : run.overrides) row.append(",").append(CsvField(PlainValue(ov.value)));
      for (const auto& c : kResultColumns) row.append(",").append(summary ? CsvField(JsonField(*summary, c.second)) : "");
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

  // Passes a stop request on to the running children: the first signal as SIGTERM (each
  // stops at its next step and writes its outputs), a second one as SIGKILL.
  std::atomic<bool> workers_finished{false};
  std::thread monitor([&] {
    int passed_on = 0;
    while (!workers_finished.load()) {
      const int received = !stop_requested()         ? 0
                           : options.interrupt_count ? std::max(1, options.interrupt_count())
                                                     : 1;
      if (received > passed_on) {
        const bool kill = received >= 2;
        const size_t n = children.SignalAll(kill ? SIGKILL : SIGTERM);
        passed_on = received;
        std::lock_guard lock(progress_mutex);
        progress.Clear();
        if (!options.quiet)
          std::fprintf(stderr,
                       kill ? "shotdyn: sweep: second stop request: killing %zu running run%s\n"
                            : "shotdyn: sweep: stopping: no new runs start, %zu running run%s asked to stop (again "
                              "to kill them); sweep.csv will list every run, and the same command resumes\n",
                       n, n == 1 ? "" : "s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::vector<std::thread> workers;
  for (int w = 0; w < std::min<int>(jobs, static_cast<int>(mine.size())); ++w) workers.emplace_back(work);
  for (auto& t : workers) t.join();
  workers_finished.store(true);
  monitor.join();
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
