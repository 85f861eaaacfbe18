#include "apps/shotdyn/ensemble.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>

#include "lib/io/case_reader.h"
#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

constexpr int kMaxMembers = 1000;
constexpr double kMaxRelative = 0.5;  // "small" perturbations; beyond ±50 % a key is being swept, not perturbed

InputError OptionError(const std::string& option, const std::string& message) {
  return InputError("option '" + option + "'", "", 0, message);
}

}  // namespace

EnsembleSpec ParseEnsemble(int members, const std::vector<std::string>& perturb, std::uint64_t seed) {
  EnsembleSpec spec;
  if (members < 1 || members > kMaxMembers)
    throw OptionError("--ensemble", "expected 1 to " + std::to_string(kMaxMembers) + " members, got " + std::to_string(members));
  if (members > 1 && perturb.empty())
    throw OptionError("--ensemble", "an ensemble needs at least one --perturb KEY=REL (its members would be identical)");
  if (members == 1 && !perturb.empty())
    throw OptionError("--perturb", "perturbations need an ensemble of at least 2 members (--ensemble M)");
  spec.members = members;
  spec.seed = seed;
  std::set<std::string> seen;
  for (const std::string& item : perturb) {
    const CaseOverride o = ParseOverride(item);
    char* end = nullptr;
    const double rel = std::strtod(o.value.c_str(), &end);
    if (end == o.value.c_str() || *end != '\0' || !(rel > 0 && rel <= kMaxRelative))
      throw OptionError("--perturb", "'" + item + "': expected KEY=REL with 0 < REL <= " + FormatDouble(kMaxRelative) +
                                         " (a relative amplitude)");
    if (!seen.insert(o.key).second) throw OptionError("--perturb", "'" + o.key + "' is perturbed twice");
    spec.perturb.push_back({o.key, rel});
  }
  return spec;
}

std::vector<double> EnsembleBaseValues(const EnsembleSpec& spec, std::string_view case_text, const std::string& source) {
  std::vector<double> values;
  for (const EnsemblePerturbation& p : spec.perturb) {
    if (IsIntegerAtKey(case_text, source, p.key))
      throw OptionError("--perturb", "'" + p.key + "' is an integer: only real values are perturbed");
    const double value = NumberAtKey(case_text, source, p.key);
    if (value == 0) throw OptionError("--perturb", "'" + p.key + "' is 0 in the case: a relative perturbation of it is 0");
    values.push_back(value);
  }
  return values;
}

std::vector<CaseOverride> MemberOverrides(const EnsembleSpec& spec, std::span<const double> base_values, int member) {
  std::mt19937_64 rng(spec.seed * 1000003ULL + static_cast<unsigned long long>(member));
  std::vector<CaseOverride> out;
  for (size_t i = 0; i < spec.perturb.size(); ++i) {
    // u uniform in [−1, 1) from the top 53 bits, the same on every platform.
    const double u = 2.0 * std::ldexp(static_cast<double>(rng() >> 11), -53) - 1.0;
    out.push_back({spec.perturb[i].key, FormatDouble(base_values[i] * (1.0 + spec.perturb[i].relative * u))});
  }
  return out;
}

std::string MemberSuffix(int member) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_m%03d", member);
  return suffix;
}

EnsembleStats MemberStats(std::span<const double> values) {
  EnsembleStats st;
  st.n = static_cast<int>(values.size());
  if (values.empty()) return st;
  double sum = 0;
  for (double v : values) sum += v;
  st.mean = sum / st.n;
  // Two passes: the spread of values that agree to many digits, without cancellation.
  double sq = 0;
  for (double v : values) sq += (v - st.mean) * (v - st.mean);
  st.spread = st.n > 1 ? std::sqrt(sq / (st.n - 1)) : 0.0;
  st.standard_error = st.spread / std::sqrt(static_cast<double>(st.n));
  return st;
}

}  // namespace shotdyn
