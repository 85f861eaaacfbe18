#pragma once
// SIGINT / SIGTERM as a request to stop: while an InterruptHandler lives, either
// signal sets a flag (InterruptFlag(), handed to the solver as
// SolverOptions::interrupt) instead of killing the process, so the run stops at
// its next step and writes what it computed. The handler is installed with
// SA_RESETHAND: a second signal gets the default action and ends the process at
// once (leaving only a `.partial-<pid>` staging folder, which nothing reads).

#include <atomic>

namespace shotdyn {

class InterruptHandler {
 public:
  InterruptHandler();   ///< installs the handlers (throws std::system_error if it cannot)
  ~InterruptHandler();  ///< restores the previous ones
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
};

/// Set (never cleared) by the first SIGINT or SIGTERM while an InterruptHandler lives.
[[nodiscard]] const std::atomic<bool>& InterruptFlag();

/// The signal that set the flag (SIGINT or SIGTERM), 0 if none did.
[[nodiscard]] int InterruptSignal();

}  // namespace shotdyn
