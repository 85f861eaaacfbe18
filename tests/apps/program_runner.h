#pragma once
// Helpers for tests that run the real shotdyn program (SHOTDYN_PROGRAM): run it to
// completion or start it in the background and signal it, write small cases, read
// its outputs.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace shotdyn::test {

namespace fs = std::filesystem;

struct ProgramResult {
  int exit_code = -1;  ///< -1 when it did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// Runs `SHOTDYN_PROGRAM args` through the shell and waits for it.
inline ProgramResult RunProgram(const std::string& args) {
  const std::string cmd = std::string(SHOTDYN_PROGRAM) + " " + args + " 2>&1";
  ProgramResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The program running in the background, its stdout and stderr going to `log`.
class BackgroundProgram {
 public:
  BackgroundProgram(const std::vector<std::string>& args, const fs::path& log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> argv;
      std::string program = SHOTDYN_PROGRAM;
      argv.push_back(program.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~BackgroundProgram() {
    if (pid_ > 0 && !reaped_) {  // a failed test must not leave the child running
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  BackgroundProgram(const BackgroundProgram&) = delete;
  BackgroundProgram& operator=(const BackgroundProgram&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  void Signal(int signal_number) const { ::kill(pid_, signal_number); }
  /// Exit code, or -1 - signal when the signal killed it.
  int Wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? -1 - WTERMSIG(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

/// Polls `condition` every 20 ms for up to `timeout`; true once it holds.
template <typename Condition>
bool WaitFor(Condition condition, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

/// A folder path for one test that does not exist (what an earlier run left there is
/// removed): for an output folder the program is to create, or must not create on bad input.
inline fs::path AbsentDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("shotdyn-apps-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

/// A fresh, empty folder for one test.
inline fs::path FreshDir(const std::string& name) {
  const fs::path d = AbsentDir(name);
  fs::create_directories(d);
  return d;
}

/// A short spinning, bowed, pin-pinned rod (6 elements, outputs every 1 ms, snapshots at
/// 5 and 10 ms); `run_extra` and `solver_extra` add keys to [run] and [solver].
inline fs::path WriteRodCase(const fs::path& dir, const std::string& name, double t_end_s,
                             const std::string& run_extra = "", const std::string& solver_extra = "") {
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << "title = \"short spinning bowed rod\"\n[run]\nt_end = " << t_end_s << "\n"
                      << run_extra << "\n[solver]\n" << solver_extra << R"(
[[part]]
name = "rod"
elements = 6
[part.material]
E = 210e9
nu = 0.3
rho = 7850
[[part.section]]
length = 0.5
outer_diameter = 0.01
[part.bow]
shape = "half-sine"
amplitude_y = 1e-3
[[pin]]
node = 0
[[pin]]
node = 6
mode = "axis"
[initial]
spin_rate = 100.0
[output]
interval = 1e-3
snapshot_times = [0.005, 0.01]
)";
  return file;
}

inline std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json ReadJson(const fs::path& file) { return nlohmann::json::parse(ReadText(file)); }

}  // namespace shotdyn::test
