#pragma once
// Progress lines on stderr for long runs and sweeps: one line rewritten in place
// ("\r" + clear-to-end), at most five times a second, only when stderr is a
// terminal (so logs, pipes and CI output stay clean) and not asked to be quiet.

#include <chrono>
#include <string>

namespace shotdyn {

/// "3 s", "4 min 05 s", "1 h 02 min".
[[nodiscard]] std::string FormatDuration(double seconds);

class ProgressLine {
 public:
  /// Enabled only when `wanted` and stderr is a terminal.
  explicit ProgressLine(bool wanted);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  [[nodiscard]] bool Enabled() const { return enabled_; }
  /// Shows `text`, unless the previous update was under 0.2 s ago and `force` is false.
  void Show(const std::string& text, bool force = false);
  /// Clears the line (before ordinary output, and at the end).
  void Clear();
  /// Seconds since construction.
  [[nodiscard]] double Elapsed_s() const;

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Progress of one integration, fed from the solver observer at each output time:
/// "t = 2.1 ms of 8 ms (26 %), 105 outputs, 1.2 s elapsed, ETA 3 s".
class RunProgress {
 public:
  RunProgress(bool wanted, double t_end_s) : line_(wanted), t_end_s_(t_end_s) {}
  void Observe(double t_s);
  void Finish() { line_.Clear(); }

 private:
  ProgressLine line_;
  double t_end_s_;
  long outputs_ = 0;
};

}  // namespace shotdyn
