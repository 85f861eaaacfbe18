#pragma once
// Builds the loads a case describes (nodal forces, gravity, base pressure, distributed
// axial force, bands against the bore, rifling, sabot–penetrator interfaces) on a model
// whose parts and nodes already exist.

#include <memory>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/loads/load.h"

namespace shotdyn {

class ShotModel;

[[nodiscard]] std::vector<std::unique_ptr<Load>> BuildLoads(const CaseSpec& spec, const ShotModel& model);

}  // namespace shotdyn
