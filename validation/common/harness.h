#pragma once
// Validation harness: load a validation case, run it through the library (model,
// IDA solver, recorder) in memory, linearise a model for its natural
// frequencies, and report pass/fail lines. Used by every validation/<case>/check_*.cpp.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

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

/// Natural frequencies [Hz] (sorted, ascending, > `min_hz`) of the model linearised
/// about state (y, yp), with pinned components eliminated. Dense: small models only.
[[nodiscard]] std::vector<double> NaturalFrequenciesHz(const ShotModel& model, std::span<const double> y,
                                                       std::span<const double> yp, double min_hz = 1e-3);

/// As NaturalFrequenciesHz, but by shift-invert about a real shift σ = 2π shift_hz:
/// eigenvalues μ = 1/(s − σ) of −(B + σA)⁻¹A, so the lowest modes are the largest
/// eigenvalues and keep full relative accuracy. NaturalFrequenciesHz works on −A⁻¹B,
/// whose norm is set by the stiffest (rotary-inertia, ~1e5-1e6 Hz) modes; its lowest
/// frequencies then carry absolute errors ~1e-3 Hz (the y/z pairs split by up to 3e-4
/// relative). Use this one for convergence studies of the low modes.
[[nodiscard]] std::vector<double> LowNaturalFrequenciesHz(const ShotModel& model, std::span<const double> y,
                                                          std::span<const double> yp, double min_hz = 1e-3,
                                                          double shift_hz = 1.0);

/// Collapses frequencies that agree within rel_tol (the y and z planes of a round rod).
[[nodiscard]] std::vector<double> DistinctFrequencies(const std::vector<double>& f, double rel_tol = 1e-6);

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
