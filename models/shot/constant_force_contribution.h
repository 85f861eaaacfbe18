#pragma once
// ConstantForceContribution: a load known to be a constant force f_G on one node, fixed in
// state and time (a node's weight m g, a column's end load: a ConstantNodalForce without a
// moment) as a contribution. It subtracts the stored f_G from the node's v rows, the same
// r − f a LoadContribution forms, without gathering the node's state or evaluating the load
// at every residual; gravity is one per node, so on a fine mesh this is a third of all
// contributions. It declares no Jacobian entries. The load stays owned here, so the model's
// views of it (outputs, the energy audit) keep pointing at it.

#include <memory>

#include "models/loads/load.h"
#include "models/shot/contribution.h"

namespace shotdyn {

class ConstantNodalForce;

class ConstantForceContribution final : public Contribution {
 public:
  /// `load` must be the constant force f_G [N] on `node` (not checked: the builder passes a
  /// ConstantNodalForce's own node and Force_G(), and only for one without a moment).
  ConstantForceContribution(std::unique_ptr<Load> load, int node, const Vec3<double>& f_G)
      : load_(std::move(load)), node_(node), f_G_(f_G) {}
  [[nodiscard]] std::string Name() const override { return load_->Name(); }
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  void AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows, std::span<double> r) const override;
  void Jacobian(const EvalPoint& /*at*/, double /*cj*/, std::span<double> /*jac*/) const override {}

 private:
  std::unique_ptr<Load> load_;
  int node_;
  Vec3<double> f_G_;
};

/// The contribution of `load`: a ConstantForceContribution when `as_constant_force` is the
/// same object as a ConstantNodalForce (the builder's view of it, not a cast) and it has no
/// moment; otherwise the LoadContribution adapter.
[[nodiscard]] std::unique_ptr<Contribution> LoadAsContribution(std::unique_ptr<Load> load,
                                                               const ConstantNodalForce* as_constant_force);

}  // namespace shotdyn
