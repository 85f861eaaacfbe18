// Fuzz target: ReadCaseString on arbitrary bytes. The contract under test: any input
// either reads into a CaseSpec whose basic invariants hold, or throws InputError.
// An accepted case of up to kMaxModelElements elements is then built into a ShotModel
// (std::invalid_argument there is bad input too, as `shotdyn run` reports it), and its
// residual and Jacobian are evaluated at the initial state, as the first solver call
// does. Any other exception, a crash, a sanitizer report, a hang or a leak is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"

namespace {

// Larger models cost more per input than they add in coverage.
constexpr long long kMaxModelElements = 40;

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
    if (elements <= kMaxModelElements) {
      try {
        const shotdyn::ShotModel model(spec);
        const auto n = static_cast<std::size_t>(model.Size());
        std::vector<double> y0(n), yp0(n), r(n);
        std::vector<double> values(static_cast<std::size_t>(model.JacobianPattern().NonZeros()));
        model.InitialState(0.0, y0, yp0);
        (void)model.Residual(0.0, y0, yp0, r);
        (void)model.Jacobian(0.0, y0, yp0, 1.0, values);
      } catch (const std::invalid_argument&) {
        // a node reference that does not resolve: bad input, exit 2 in `shotdyn run`
      }
    }
  } catch (const shotdyn::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
