#include "apps/shotdyn/plot_command.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <filesystem>
#include <iostream>
#include <vector>

#include "apps/shotdyn/run_command.h"

extern char** environ;

#ifndef SHOTDYN_PLOT_PYTHON
#define SHOTDYN_PLOT_PYTHON "/usr/bin/python3"
#endif

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The script next to the sources (build tree) or installed under share/shotdyn.
std::optional<fs::path> Script(const std::string& program) {
  std::vector<fs::path> candidates;
#ifdef SHOTDYN_SOURCE_SCRIPT
  candidates.emplace_back(SHOTDYN_SOURCE_SCRIPT);
#endif
  if (!program.empty()) candidates.push_back(fs::path(program).parent_path() / ".." / "share" / "shotdyn" / "plot_run.py");
  for (const auto& c : candidates)
    if (fs::exists(c)) return c;
  return std::nullopt;
}

}  // namespace

int PlotCommand(const PlotCommandOptions& options) {
  const fs::path dir(options.dir);
  if (!fs::exists(dir / "history.csv") && !fs::exists(dir / "sweep.csv") && !fs::exists(dir / "converge.csv")) {
    std::cerr << "shotdyn: error: " << options.dir
              << ": not a run folder (no history.csv), a sweep folder (no sweep.csv) or a converge folder (no "
                 "converge.csv)\n";
    return kExitBadInput;
  }
  const std::string python = SHOTDYN_PLOT_PYTHON;
  if (!fs::exists(python)) {
    std::cerr << "shotdyn: error: plotting needs " << python << " with matplotlib (apt-get install python3-matplotlib)\n";
    return kExitInternalError;
  }
  if (Spawn({python, "-c", "import matplotlib, numpy"}) != 0) {
    std::cerr << "shotdyn: error: " << python
              << " cannot import matplotlib and numpy: install python3-matplotlib (apt-get install python3-matplotlib)\n";
    return kExitInternalError;
  }
  const auto script = Script(options.program);
  if (!script) {
    std::cerr << "shotdyn: error: cannot find plot_run.py (tools/ in the sources, share/shotdyn/ when installed)\n";
    return kExitInternalError;
  }
  std::vector<std::string> args = {python, script->string(), options.dir};
  if (options.output_dir) {
    args.push_back("-o");
    args.push_back(*options.output_dir);
  }
  const int code = Spawn(args);
  if (code == kExitBadInput) return kExitBadInput;
  if (code != 0) {
    std::cerr << "shotdyn: error: plot_run.py failed (exit " << code << ")\n";
    return kExitInternalError;
  }
  return kExitOk;
}

}  // namespace shotdyn
