#pragma once
// Internal to shotdyn::core (includes toml++, which is a private dependency):
// applying CaseOverrides to a parsed document. Public entry: lib/io/case_overrides.h.

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "lib/io/case_overrides.h"
#include "lib/io/input_error.h"

namespace shotdyn::detail {

/// The key of `o` as the case reader spells it (`band.front.clearance` → `band[1].clearance`),
/// valid after the override has been applied to `document`.
struct AppliedOverride {
  CaseOverride override;
  std::string canonical_key;
};

/// Applies `overrides` to `document` in order. Throws InputError(source_name, ...) naming
/// the override for a path that cannot be followed.
std::vector<AppliedOverride> ApplyOverrides(toml::table& document, const std::string& source_name,
                                            const std::vector<CaseOverride>& overrides);

/// Rethrows `error` with the override that set its key named in the message, if any
/// override's canonical key is the error's key, a prefix of it, or has it as a prefix.
[[noreturn]] void RethrowNamingOverride(const InputError& error, const std::vector<AppliedOverride>& applied);

}  // namespace shotdyn::detail
