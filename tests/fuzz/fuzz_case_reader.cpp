// Fuzz target: ReadCaseString on arbitrary bytes. The contract under test: any input
// either reads into a CaseSpec whose basic invariants hold, or throws InputError.
// Any other exception, a crash, a sanitizer report, a hang or a leak is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case_reader.h"

namespace {

void Require(bool condition) {
  if (!condition) std::abort();  // libFuzzer reports it as a crash, with the input
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const shotdyn::CaseSpec spec = shotdyn::ReadCaseString(text, "fuzz.toml", kSolvers);
    Require(std::isfinite(spec.run.t_end_s) && spec.run.t_end_s > 0.0);
    Require(!spec.parts.empty());
    long long elements = 0;
    for (const auto& part : spec.parts) {
      Require(!part.name.empty());
      elements += part.elements;
    }
    // Sizes the program will allocate for: bounded, so no accepted case can exhaust memory.
    Require(elements <= 100'000);
    Require(spec.run.t_end_s / spec.output.interval_s <= 1e6 * (1 + 1e-12));
    Require(spec.solver.max_wall_time_s >= 0.0 && std::isfinite(spec.solver.max_wall_time_s));
    Require(spec.output.interval_s > 0.0 && spec.output.interval_s <= spec.run.t_end_s);
    for (double t : spec.output.snapshot_times_s) Require(t >= 0.0 && t <= spec.run.t_end_s);
  } catch (const shotdyn::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
