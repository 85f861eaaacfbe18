#pragma once
// LoadContribution: the adapter that makes a Load (models/loads/load.h: bands, pressure,
// gravity, interfaces, a user's own…) a contribution. It gathers the load's node states,
// subtracts the wrenches from each node's v and ω rows, and its Jacobian (6 rows × 13
// columns per node) from those rows; a load ConstantInState() declares no Jacobian entries.

#include <memory>

#include "models/shot/contribution.h"

namespace shotdyn {

class LoadContribution final : public Contribution {
 public:
  explicit LoadContribution(std::unique_ptr<Load> load) : load_(std::move(load)), nodes_(load_->Nodes()) {}
  [[nodiscard]] std::string Name() const override { return load_->Name(); }
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  /// Subtracts the wrenches straight from r's rows (no local copy; the model's hot loop).
  void AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows, std::span<double> r) const override;
  void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const override;

  [[nodiscard]] const Load& GetLoad() const { return *load_; }

 private:
  /// Gathers the nodes' states and evaluates the load's wrenches into w; the node count.
  size_t Wrenches(const EvalPoint& at, std::span<NodeWrench<double>, kMaxLoadNodes> w) const;
  std::unique_ptr<Load> load_;
  std::span<const int> nodes_;  // load_->Nodes(), fixed for the run: asked once, not per evaluation
};

/// The states of a load's nodes from y, one per node of load.Nodes() (x.size() ≥ that).
void GatherLoadNodes(const Load& load, std::span<const double> y, std::span<NodeKinematics<double>> x);

}  // namespace shotdyn
