#pragma once
// The cross-checks of a case that both the reader and the model builder make, written once.
// The reader (lib/io/case/*.cpp) reports a failure at the key's file and line (InputError,
// exit 2); the builder (models/loads/build_loads.cpp) throws std::invalid_argument naming the
// key, for C++ users who fill a CaseSpec by hand and bypass the reader. Each check returns
// the expectation that failed, empty when it holds, so both say the same words.

#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case_spec.h"

namespace shotdyn::case_checks {

/// A failed check: the key relative to the table checked (e.g. "inner") and the expectation.
struct Failure {
  std::string key;
  std::string expectation;
  [[nodiscard]] explicit operator bool() const { return !expectation.empty(); }
};

/// Bands bear on the bore: with `band_count` > 0 the case needs a [bore].
[[nodiscard]] std::string BandsWithoutBore(size_t band_count, const BoreSpec& bore);

/// `name` (bore.rifling.band) names one of `bands`.
[[nodiscard]] std::string RiflingBand(std::string_view name, const std::vector<BandSpec>& bands);

/// An interface's outer and inner parts exist, differ and, unless the whole shot is fused
/// rigid (when interfaces are ignored), are flexible. Key "outer" or "inner".
[[nodiscard]] Failure InterfaceParts(const InterfaceSpec& interface, const std::vector<PartSpec>& parts,
                                     RunSpec::ShotModel shot_model);

/// The base-pressure area when [pressure] gives none: the bore's π r² [m²] (needs a bore).
[[nodiscard]] double DefaultPressureArea_m2(const BoreSpec& bore);
/// What `pressure.area` must be, for the message when it is missing without a [bore].
inline constexpr std::string_view kPressureAreaExpectation =
    "a positive number [m^2] (required without a [bore]; with one the default is pi r_bore^2)";

}  // namespace shotdyn::case_checks
