#include "models/loads/build_loads.h"

#include "models/loads/nodal_force.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

std::vector<std::unique_ptr<Load>> BuildLoads(const CaseSpec& spec, const ShotModel& model) {
  std::vector<std::unique_ptr<Load>> loads;
  for (size_t i = 0; i < spec.forces.size(); ++i) {
    const NodalForceSpec& fs = spec.forces[i];
    const int node = model.ResolveNode(fs.at);
    loads.push_back(std::make_unique<ConstantNodalForce>("nodal_force[" + std::to_string(i) + "] at " + model.NodeLabel(node), node,
                                                         Vec3<double>(fs.fx_n, fs.fy_n, fs.fz_n)));
  }
  return loads;
}

}  // namespace shotdyn
