#pragma once
#include <string_view>

namespace shotdyn {
/// The built-in default case run by `shotdyn run` with no case file (TOML text): the
/// two-piece 120 mm-class APFSDS round of DefaultCaseFile(), compiled in at build time.
[[nodiscard]] std::string_view DefaultCaseToml();
/// The repository file the default is built from, relative to the source root.
[[nodiscard]] std::string_view DefaultCaseFile();
}  // namespace shotdyn
