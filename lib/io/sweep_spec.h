#pragma once
// A parameter sweep: a base case and the case keys to vary (`shotdyn sweep`).
// File format and semantics: docs/workflows.md. ReadSweepFile expands the file
// into its list of runs, each a set of CaseOverrides on the base case, so a
// sweep key uses exactly the `--set` path syntax (lib/io/case_overrides.h).

#include <cstdint>
#include <string>
#include <vector>

#include "lib/io/case_overrides.h"

namespace shotdyn {

struct SweepParameter {
  std::string key;  ///< dotted case key, as written in `vary.key`
  /// How the values were given: "values", "factors", "range" or "random".
  std::string mode;
};

struct SweepRun {
  int index = 0;                         ///< 0-based; outputs go to run_NNNN
  std::vector<CaseOverride> overrides;   ///< one per parameter, in parameter order
};

struct SweepSpec {
  std::string source;                    ///< the sweep file
  std::string base_case;                 ///< resolved path of `base`
  std::string combine;                   ///< "grid", "zip" or "random"
  /// `set`: overrides applied to every run before its swept values (e.g. a coarse mesh
  /// for a quick study); a key may not be both set and varied.
  std::vector<CaseOverride> fixed_overrides;
  std::vector<SweepParameter> parameters;
  std::vector<SweepRun> runs;
};

/// The overrides a run applies to the base case: the sweep's `set`, then the run's own.
[[nodiscard]] std::vector<CaseOverride> OverridesWithSet(const SweepSpec& sweep, const std::vector<CaseOverride>& own);

/// Reads and expands a sweep file. A factor multiplies the base case's value (rounded
/// for an integer key); random samples come from a 64-bit Mersenne twister seeded with
/// `random.seed`, uniform on [min, max] (log-uniform with `scale = "log"`), drawn run by
/// run, parameter by parameter, so they depend only on the file. Throws InputError
/// naming the sweep file and key for any bad input (the base case itself is validated
/// by the caller with each run's overrides).
[[nodiscard]] SweepSpec ReadSweepFile(const std::string& path);

}  // namespace shotdyn
