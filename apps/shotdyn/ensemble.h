#pragma once
// An ensemble of runs (issue 11 item 6), shared by `converge` and `sweep`: where a launch
// value depends roughly on the case (a band strike that comes or goes with a 1 % change),
// one run's value is not a prediction, so each run is repeated M times with small seeded
// perturbations of real case keys and the statistics of the members are reported.
//
// Member m draws, per perturbed key, u uniform in [−1, 1) from a 64-bit Mersenne twister
// seeded with seed · 1000003 + m, and sets the key to value · (1 + REL · u). The draws
// depend only on (seed, m, the order of the --perturb options), so every level of a
// convergence study and every variant of a sweep sees member m's same draws (common random
// numbers: the members' sampling noise then cancels from the differences between levels or
// variants).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lib/io/case_overrides.h"

namespace shotdyn {

struct EnsemblePerturbation {
  std::string key;            ///< a real-valued case key (--set path syntax)
  double relative = 0.0;      ///< REL: the member's value is within ±REL of the base value
};

struct EnsembleSpec {
  int members = 1;            ///< 1 = no ensemble
  std::uint64_t seed = 1;
  std::vector<EnsemblePerturbation> perturb;
};

/// Checks and parses `--ensemble M --perturb KEY=REL... --seed S`. Throws InputError naming
/// the option (`--ensemble`, `--perturb`) for: M outside 1 … 1000, M > 1 without a
/// perturbation, a perturbation without M > 1, REL not a number in (0, 0.5], a key given
/// twice. Keys are checked against a case by EnsembleBaseValues.
[[nodiscard]] EnsembleSpec ParseEnsemble(int members, const std::vector<std::string>& perturb, std::uint64_t seed);

/// The base value of every perturbed key in `case_text` (the case with the run's own
/// overrides applied). Throws InputError naming the key when it is absent, not a number, an
/// integer (only real values are perturbed) or 0 (a relative perturbation of it is 0).
[[nodiscard]] std::vector<double> EnsembleBaseValues(const EnsembleSpec& spec, std::string_view case_text,
                                                     const std::string& source);

/// Member m's overrides: each perturbed key at base · (1 + REL · u_m).
[[nodiscard]] std::vector<CaseOverride> MemberOverrides(const EnsembleSpec& spec, std::span<const double> base_values,
                                                        int member);

/// "_m007": the suffix of member m's run folder.
[[nodiscard]] std::string MemberSuffix(int member);

/// The mean and the sample standard deviation (0 for one value) of the members' values;
/// NaN when any is NaN (a member without the value).
struct EnsembleStats {
  double mean = 0.0;
  double spread = 0.0;          ///< sample standard deviation
  double standard_error = 0.0;  ///< spread / sqrt(n): the uncertainty of the mean
  int n = 0;
};
[[nodiscard]] EnsembleStats MemberStats(std::span<const double> values);

}  // namespace shotdyn
