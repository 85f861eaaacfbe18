// Soak: 500 short runs in one process through the library API (case text → CaseSpec →
// ShotModel → CreateSolver → Solve with a Recorder observing), as a sweep or a GUI
// would drive it. Memory must stay flat: the resident set after the last run is
// compared with the one after a warm-up.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "lib/io/case_reader.h"
#include "models/output/recorder.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

// Two pins as constraints (so IDACalcIC, the multipliers and KLU all run), a bow and
// spin: every part of the run path, in about 10 ms.
constexpr const char* kTinyCase = R"(
[run]
t_end = 0.004
[[part]]
name = "rod"
elements = 4
[part.material]
E = 210e9
nu = 0.3
rho = 7850
[[part.section]]
length = 0.4
outer_diameter = 0.01
[part.bow]
shape = "half-sine"
amplitude_y = 1e-3
[[pin]]
node = 0
[[pin]]
node = 4
mode = "axis"
[initial]
spin_rate = 100.0
[output]
interval = 4e-4
)";

/// VmRSS of this process [kB], from /proc/self/status; -1 if unavailable.
long ResidentKb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

/// One complete run; returns the integrator's summary.
SolverSummary OneRun(const std::string& solver_name) {
  const CaseSpec spec = ReadCaseString(kTinyCase, "soak.toml", SolverNames());
  const ShotModel model(spec);
  RecorderOptions recorder_options;  // no files: history kept in memory
  recorder_options.history_nodes = {0, 2, 4};
  Recorder recorder(model, recorder_options);
  std::vector<double> times;
  for (int i = 1; i <= 10; ++i) times.push_back(4e-4 * i);
  auto solver = CreateSolver(solver_name, spec.solver);
  const SolverSummary summary =
      Simulate(model, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
        recorder.Observe(t, y);
        return true;
      });
  recorder.Close();
  return summary;
}

// GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address; clang reports it through
// __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define SHOTDYN_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHOTDYN_UNDER_ASAN 1
#endif
#endif

TEST(Soak, FiveHundredRunsInOneProcessWithFlatMemory) {
#if defined(SHOTDYN_UNDER_ASAN)
  // ASan's quarantine holds freed memory back, so RSS grows by design; LeakSanitizer
  // checks the same runs for leaks in that build instead.
  GTEST_SKIP() << "resident-set comparison is meaningless under AddressSanitizer";
#endif
  ASSERT_GT(ResidentKb(), 0) << "no VmRSS in /proc/self/status";
  constexpr int kWarmUp = 50;  // allocator pools, KLU and SUNDIALS first-use allocations settle
  constexpr int kRuns = 500;
  const auto start = std::chrono::steady_clock::now();
  long after_warm_up_kb = 0;
  long steps_first = -1;
  for (int run = 0; run < kRuns; ++run) {
    // Alternate the two linear solvers so both code paths are soaked.
    const SolverSummary s = OneRun(run % 2 == 0 ? "ida-klu" : "ida-dense");
    ASSERT_TRUE(s.Succeeded()) << "run " << run << ": " << s.message;
    if (run == 0) steps_first = s.steps;
    if (run % 2 == 0) {
      ASSERT_EQ(s.steps, steps_first) << "run " << run << " took a different path";
    }
    if (run == kWarmUp - 1) after_warm_up_kb = ResidentKb();
  }
  const long final_kb = ResidentKb();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("rss_after_warm_up_kb", static_cast<int>(after_warm_up_kb));
  RecordProperty("rss_final_kb", static_cast<int>(final_kb));
  std::printf("soak: %d runs in %.1f s; VmRSS %ld kB after %d runs, %ld kB after %d\n", kRuns, seconds,
              after_warm_up_kb, kWarmUp, final_kb, kRuns);
  // Tolerance: 256 kB over the 450 runs after the warm-up, i.e. a leak of more than
  // ~580 bytes per run fails. One run allocates the model, the IDA memory, the KLU
  // factors and the recorder (tens of kB), so leaking any of those, or any SUNDIALS
  // handle, fails by far; glibc's arena trimming moves RSS by a few pages, well inside.
  // Measured: +8 kB over the 450 runs as built; with a deliberate 1 kB-per-run leak
  // added to OneRun, +472 kB and this check failed.
  EXPECT_LE(final_kb - after_warm_up_kb, 256) << "VmRSS grew from " << after_warm_up_kb << " kB to " << final_kb
                                              << " kB over " << kRuns - kWarmUp << " runs";
}

}  // namespace
}  // namespace shotdyn
