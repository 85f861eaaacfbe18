#pragma once
// `shotdyn info [CASE.toml] [--set KEY=VALUE]... [--json]`: the model as built —
// parts, nodes, elements, mass, CG, inertias, bands, bore, the first free–free
// natural frequencies and the critical whirl speed estimate, DAE size, Jacobian
// non-zeros and memory. Nothing is integrated or written.

#include <optional>
#include <string>
#include <vector>

namespace shotdyn {

struct InfoCommandOptions {
  std::optional<std::string> case_path;  ///< none = the built-in default case
  std::vector<std::string> overrides;    ///< --set
  bool json = false;
  int modes = 6;                         ///< distinct frequencies to list
};

[[nodiscard]] int InfoCommand(const InfoCommandOptions& options);

}  // namespace shotdyn
