#pragma once
#include <string_view>

namespace shotdyn {
/// The built-in default case run by `shotdyn run` with no case file (TOML text).
[[nodiscard]] std::string_view DefaultCaseToml();
}  // namespace shotdyn
