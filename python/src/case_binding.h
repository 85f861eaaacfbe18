#pragma once
// shotdyn._shotdyn.Case: a case read and validated, with where it came from, so that
// further overrides (Case.with_overrides, the options of Case.run) re-read it from the
// start through the same reader and override machinery as `shotdyn run --set`.

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/io/case_input.h"

namespace shotdyn::python {

struct CaseData {
  std::optional<std::string> path;  ///< the case file; none for a string or the default
  std::string text;                 ///< the string's text (empty for a file)
  std::string source;               ///< name in messages (the path, or e.g. "<string>")
  std::vector<CaseOverride> overrides;
  CaseInput input;                  ///< validated spec and the text as run
};

/// Reads a case; throws InputError.
[[nodiscard]] std::shared_ptr<CaseData> LoadCase(std::optional<std::string> path, std::string text,
                                                       std::string source, std::vector<CaseOverride> overrides);

/// "key" / "value" pairs (the values TOML text) into CaseOverrides.
[[nodiscard]] std::vector<CaseOverride> ToOverrides(const std::vector<std::pair<std::string, std::string>>& pairs);

void RegisterCase(pybind11::module_& m);

}  // namespace shotdyn::python
