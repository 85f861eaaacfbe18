#pragma once
// Validation harness: load a validation case, run it through the library (model,
// IDA solver, recorder) in memory, and report pass/fail lines. Used by every
// validation/<case>/check_*.cpp. Checks that need natural frequencies take them from the
// library's modal analysis (models/analysis/modal.h, as `shotdyn info` does) and compare
// them with their own analytic references.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "lib/solve/solver.h"
#include "models/shot/shot_model.h"

namespace shotdyn::validation {

/// Command line shared by the checks: --quick (CI size), --out DIR (CSV output folder).
struct CheckArgs {
  bool quick = false;
  std::string out_dir = ".";
  std::string source_dir;  ///< validation/ folder of the sources (for case files)
};
[[nodiscard]] CheckArgs ParseArgs(int argc, char** argv);

/// Reads validation/<relative_path> with the real case reader.
[[nodiscard]] CaseSpec LoadCase(const CheckArgs& args, const std::string& relative_path);

/// Observer receiving (t, y) at each output time.
using StateObserver = std::function<void(double t, std::span<const double> y)>;

/// Integrates the case from its initial state to run.t_end with outputs every
/// `interval_s`, calling `observe` at each; returns the solver summary.
SolverSummary Simulate(const CaseSpec& spec, const ShotModel& model, double interval_s, const StateObserver& observe);

/// Runs `jobs` on up to `threads` threads (each job builds its own model and solver).
void RunParallel(std::vector<std::function<void()>> jobs, int threads = 2);

/// Prints a PASS/FAIL line and records the outcome.
class Report {
 public:
  explicit Report(std::string name) : name_(std::move(name)) {}
  void Check(const std::string& what, double computed, double reference, double rel_tol, const std::string& unit);
  void CheckLess(const std::string& what, double value, double limit, const std::string& unit);
  /// Passes when value >= limit (e.g. an observed convergence order).
  void CheckAtLeast(const std::string& what, double value, double limit, const std::string& unit);
  void CheckTrue(const std::string& what, bool ok, const std::string& detail);
  /// Prints the closing line "N passed, M failed" and returns the exit code (0 if all passed).
  [[nodiscard]] int Finish() const;

 private:
  std::string name_;
  int passed_ = 0, failed_ = 0;
};

/// Writes a CSV with a header row (simple helper around CsvWriter).
void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows);

}  // namespace shotdyn::validation
