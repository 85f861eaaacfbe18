#include "lib/io/case_checks.h"

#include <algorithm>
#include <numbers>

#include "lib/io/case/case_table.h"

namespace shotdyn::case_checks {

using case_reading::Closest;
using case_reading::JoinQuoted;
using case_reading::Quoted;

std::string BandsWithoutBore(size_t band_count, const BoreSpec& bore) {
  if (band_count == 0 || bore.present) return {};
  return "a band needs a [bore] to bear on; add a [bore] table (radius, muzzle_x)";
}

std::string RiflingBand(std::string_view name, const std::vector<BandSpec>& bands) {
  std::vector<std::string_view> names;
  for (const BandSpec& band : bands) names.emplace_back(band.name);
  if (std::find(names.begin(), names.end(), name) != names.end()) return {};
  std::string message = "no band named " + Quoted(name, '"');
  if (names.empty()) return message + "; the case has no [[band]] tables";
  if (const auto best = Closest(name, names)) message += "; did you mean " + Quoted(*best, '"') + "?";
  return message + " (bands: " + JoinQuoted(names, '"') + ")";
}

Failure InterfaceParts(const InterfaceSpec& interface, const std::vector<PartSpec>& parts,
                       RunSpec::ShotModel shot_model) {
  const auto find = [&](const std::string& name) {
    const auto it = std::find_if(parts.begin(), parts.end(), [&](const PartSpec& p) { return p.name == name; });
    return it == parts.end() ? nullptr : &*it;
  };
  const PartSpec* outer = find(interface.outer);
  const PartSpec* inner = find(interface.inner);
  if (outer == nullptr) return {"outer", "no part named " + Quoted(interface.outer, '"')};
  if (inner == nullptr) return {"inner", "no part named " + Quoted(interface.inner, '"')};
  if (outer == inner) {
    return {"inner", "expected a part other than the outer part " + Quoted(outer->name, '"') +
                         ", got the same part (an interface joins two different parts)"};
  }
  // The links interpolate along the outer part's beam elements and attach to the inner part's
  // nodes, neither of which a rigid part has. A fused rigid shot ignores its interfaces.
  for (const auto& [key, part] : {std::pair{"outer", outer}, std::pair{"inner", inner}}) {
    if (shot_model == RunSpec::ShotModel::kFlexible && part->model == PartSpec::Model::kRigid)
      return {key, "expected a flexible part, got " + Quoted(part->name, '"') +
                       ", which has part.model = \"rigid\": an interface cannot join a rigid part (its links"
                       " interpolate along the outer part's beam elements and attach to the inner part's nodes);"
                       " for a stiff part raise its material.E, or fuse the whole shot with run.shot_model = \"rigid\""};
  }
  return {};
}

double DefaultPressureArea_m2(const BoreSpec& bore) { return std::numbers::pi * bore.radius_m * bore.radius_m; }

}  // namespace shotdyn::case_checks
