#pragma once
// Validation harness: load a validation case, run it through the library (model,
// IDA solver, recorder) in memory, and report pass/fail lines. Used by every
// validation/<case>/check_*.cpp. Checks that need natural frequencies take them from the
// library's modal analysis (models/analysis/modal.h, as `shotdyn info` does) and compare
// them with their own analytic references.

#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "lib/solve/solver.h"
#include "models/output/launch_parameters.h"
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
/// `system` is the case's ShotModel or, with output.energy_audit, its EnergyAuditSystem.
SolverSummary Simulate(const CaseSpec& spec, const DaeSystem& system, double interval_s, const StateObserver& observe);

/// Runs `jobs` on up to `threads` threads (each job builds its own model and solver).
void RunParallel(std::vector<std::function<void()>> jobs, int threads = 2);

/// Where the peak of a sweep lies: samples ordered by x, the vertex of the parabola through
/// the sample of largest y and its two neighbours (that sample's x when it is the first or the
/// last, or when the three do not curve downwards). E.g. the speed of a whirl resonance,
/// ParabolicPeak(runs, &Run::speed_hz, &Run::max_amp_m).
template <typename Sample, typename X, typename Y>
[[nodiscard]] double ParabolicPeak(const std::vector<Sample>& samples, X x, Y y) {
  const auto x_of = [&](size_t i) -> double { return std::invoke(x, samples[i]); };
  const auto y_of = [&](size_t i) -> double { return std::invoke(y, samples[i]); };
  size_t k = 0;
  for (size_t i = 1; i < samples.size(); ++i)
    if (y_of(i) > y_of(k)) k = i;
  if (k == 0 || k + 1 == samples.size()) return x_of(k);
  const double x0 = x_of(k - 1), x1 = x_of(k), x2 = x_of(k + 1);
  const double y0 = y_of(k - 1), y1 = y_of(k), y2 = y_of(k + 1);
  const double d0 = (y1 - y0) / (x1 - x0), d1 = (y2 - y1) / (x2 - x1), a = (d1 - d0) / (x2 - x0);
  if (a >= 0) return x1;
  return 0.5 * (x0 + x1) - d0 / (2 * a);
}

/// Analytic mass properties of a part that is one solid circular cylinder (length L, diameter
/// d, density ρ): m = ρ π d²/4 L, axial I_a = m d²/8 and transverse I_t = m L²/12 + m d²/16
/// about the CG; and the transverse inertia of its N-element lumped mesh, whose trapezoidal
/// node masses give Σ m x² = m L²/12 (1 + 2/N²) (the rotary inertia sums exactly).
struct SolidCylinder {
  double length_m = 0, diameter_m = 0, mass_kg = 0;
  double axial_kg_m2 = 0, transverse_kg_m2 = 0, transverse_lumped_kg_m2 = 0;
};
[[nodiscard]] SolidCylinder SolidCylinderOf(const PartSpec& part);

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

/// The launch values at exit the checks compare, by summary.json's names (t_s,
/// axial_velocity_m_s, pitch_rad, yaw_rad, pitch_rate_rad_s, yaw_rate_rad_s, bounce_y_m,
/// bounce_z_m, bounce_velocity_y_m_s, bounce_velocity_z_m_s, spin_rate_rad_s, bend_m), as
/// LaunchParameterScale (models/output/launch_scale.h) takes them.
[[nodiscard]] std::map<std::string, double> LaunchValuesByName(const LaunchState& e);

/// Writes a CSV with a header row (simple helper around CsvWriter).
void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows);

}  // namespace shotdyn::validation
