#pragma once
// SIGINT / SIGTERM as a request to stop: while an InterruptHandler lives, either
// signal sets a flag (InterruptFlag(), handed to the solver as
// SolverOptions::interrupt) instead of killing the process, so the run stops at
// its next step and writes what it computed. The handler is installed with
// SA_RESETHAND: a second signal gets the default action and ends the process at
// once (leaving only a `.partial-<pid>` staging folder, which nothing reads).
// A sweep, which must still write sweep.csv after stopping its runs, counts every
// signal instead (SecondSignal::kCount) and decides itself what a second one does.

#include <atomic>

namespace shotdyn {

/// What a second SIGINT / SIGTERM does while an InterruptHandler lives.
enum class SecondSignal {
  kDefaultAction,  ///< ends the process at once (the handler resets itself on the first)
  kCount,          ///< is only counted (InterruptCount()); the program must act on it
};

class InterruptHandler {
 public:
  /// Installs the handlers (throws std::system_error if it cannot).
  explicit InterruptHandler(SecondSignal second = SecondSignal::kDefaultAction);
  ~InterruptHandler();  ///< restores the previous ones
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
};

/// Set (never cleared) by the first SIGINT or SIGTERM while an InterruptHandler lives.
[[nodiscard]] const std::atomic<bool>& InterruptFlag();

/// The signal that set the flag (SIGINT or SIGTERM), 0 if none did.
[[nodiscard]] int InterruptSignal();

/// How many SIGINT / SIGTERM have arrived while a handler lived.
[[nodiscard]] int InterruptCount();

}  // namespace shotdyn
