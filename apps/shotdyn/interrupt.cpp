#include "apps/shotdyn/interrupt.h"

#include <signal.h>

#include <cerrno>
#include <csignal>
#include <system_error>

namespace shotdyn {
namespace {

// Only lock-free atomics may be touched from a signal handler.
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
std::atomic<int> g_count{0};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

extern "C" void OnStopSignal(int signal_number) {
  int expected = 0;
  g_signal.compare_exchange_strong(expected, signal_number);
  g_interrupted.store(true);
  g_count.fetch_add(1);
}

}  // namespace

InterruptHandler::InterruptHandler(SecondSignal second) {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  // kDefaultAction: a second signal is not caught, so it stops the process at once.
  action.sa_flags = second == SecondSignal::kDefaultAction ? SA_RESETHAND : 0;
  if (sigaction(SIGINT, &action, &g_previous_int) != 0 || sigaction(SIGTERM, &action, &g_previous_term) != 0)
    throw std::system_error(errno, std::generic_category(), "sigaction");
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>& InterruptFlag() { return g_interrupted; }

int InterruptSignal() { return g_signal.load(); }

int InterruptCount() { return g_count.load(); }

}  // namespace shotdyn
