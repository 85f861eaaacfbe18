#pragma once
// A case as a run takes it: validated (lib/io/case_reader.h) together with its TOML text
// as run, which is the file's (or string's) text with the overrides applied when there are
// any. The text is what a run writes as case.toml, so the run can be repeated from it.

#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case_overrides.h"
#include "lib/io/case_spec.h"

namespace shotdyn {

struct CaseInput {
  CaseSpec spec;
  std::string text;  ///< TOML of the case as run
};

/// ReadCaseFile, and the file's text. Throws InputError.
[[nodiscard]] CaseInput ReadCaseInputFile(const std::string& path, const std::vector<std::string>& solver_names,
                                          const std::vector<CaseOverride>& overrides = {});

/// ReadCaseString, and the text. Throws InputError.
[[nodiscard]] CaseInput ReadCaseInputString(std::string_view toml_text, const std::string& source_name,
                                            const std::vector<std::string>& solver_names,
                                            const std::vector<CaseOverride>& overrides = {},
                                            const std::string& case_dir = "");

}  // namespace shotdyn
