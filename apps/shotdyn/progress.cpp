#include "apps/shotdyn/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace shotdyn {

std::string FormatDuration(double seconds) {
  char buf[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%ld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  return buf;
}

ProgressLine::ProgressLine(bool wanted)
    : enabled_(wanted && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

ProgressLine::~ProgressLine() { Clear(); }

void ProgressLine::Show(const std::string& text, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  std::fprintf(stderr, "\r%s\033[K", text.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::Clear() {
  if (!enabled_ || !shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

double ProgressLine::Elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunProgress::Observe(double t_s) {
  ++outputs_;
  if (!line_.Enabled() || t_end_s_ <= 0) return;
  const double frac = std::min(1.0, t_s / t_end_s_);
  const double elapsed = line_.Elapsed_s();
  // Linear extrapolation in simulated time; a firing run stops at shot exit, before t_end, so this is an upper bound.
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : -1;
  char buf[200];
  std::snprintf(buf, sizeof buf, "shotdyn: t = %.4g ms of %.4g ms (%.0f %%), %ld outputs, %s elapsed, ETA %s",
                1e3 * t_s, 1e3 * t_end_s_, 100 * frac, outputs_, FormatDuration(elapsed).c_str(),
                FormatDuration(eta).c_str());
  line_.Show(buf);
}

}  // namespace shotdyn
