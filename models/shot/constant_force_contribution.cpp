#include "models/shot/constant_force_contribution.h"

#include <cassert>

#include "models/loads/nodal_force.h"
#include "models/shot/load_contribution.h"

namespace shotdyn {

void ConstantForceContribution::Declare(Footprint& f) const {
  // The v rows only: a LoadContribution also subtracts the zero moment from the ω rows, and
  // r − 0 = r exactly (signed zeros included), so leaving them out changes no bit.
  f.AddNodeRows(node_, node_offset::kVelocity, 3);
}

void ConstantForceContribution::Residual(const EvalPoint& /*at*/, std::span<double> r) const {
  for (int c = 0; c < 3; ++c) r[static_cast<size_t>(c)] = -f_G_(c);
}

void ConstantForceContribution::AddResidual(const EvalPoint& /*at*/, std::span<const CscPattern::Index> rows,
                                            std::span<double> r) const {
  for (int c = 0; c < 3; ++c) r[static_cast<size_t>(rows[static_cast<size_t>(c)])] -= f_G_(c);
}

std::unique_ptr<Contribution> LoadAsContribution(std::unique_ptr<Load> load,
                                                 const ConstantNodalForce* as_constant_force) {
  assert(as_constant_force == nullptr || static_cast<const Load*>(as_constant_force) == load.get());
  if (as_constant_force != nullptr && as_constant_force->ConstantInState()) {
    const int node = as_constant_force->Nodes()[0];
    const Vec3<double> f_G = as_constant_force->Force_G();
    return std::make_unique<ConstantForceContribution>(std::move(load), node, f_G);
  }
  return std::make_unique<LoadContribution>(std::move(load));
}

}  // namespace shotdyn
