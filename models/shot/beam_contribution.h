#pragma once
// BeamContribution: one co-rotational Timoshenko element (models/beam/beam_element.h) between
// nodes a and b: its internal forces and moments, with stiffness-proportional damping when
// the part has it, subtracted from the v and ω rows of both nodes.

#include "models/beam/beam_element.h"
#include "models/shot/contribution.h"

namespace shotdyn {

class BeamContribution final : public Contribution {
 public:
  /// `rates_in_residual`: whether the residual passes the nodes' rates to the element (true
  /// when any part of the model is damped, so undamped elements see the same arguments as
  /// before the split); the Jacobian uses them only when the element itself is damped.
  BeamContribution(std::string name, const BeamElementData& data, int node_a, int node_b, bool damped,
                   bool rates_in_residual);
  [[nodiscard]] std::string Name() const override { return name_; }
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  /// Subtracts the element's nodal loads straight from r's rows (no local copy).
  void AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows, std::span<double> r) const override;
  void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const override;
  /// Adds its 12 × 14 (+ 12 × 12) values straight into the global values (no local copy).
  void AddJacobian(const EvalPoint& at, double cj, std::span<const CscPattern::Index> scatter,
                   std::span<double> values) const override;
  void AddStoredEnergy(std::span<const double> y, double& u_j) const override;

  /// What it was built from (models/sensitivity/tangent_models.cpp rebuilds an element with
  /// another k_local from them).
  [[nodiscard]] const BeamElementData& Data() const { return data_; }
  [[nodiscard]] int NodeA() const { return a_; }
  [[nodiscard]] int NodeB() const { return b_; }
  [[nodiscard]] bool Damped() const { return damped_; }
  [[nodiscard]] bool RatesInResidual() const { return rates_in_residual_; }

 private:
  /// The element's nodal loads at this state, in ElementLoads order (= its declared rows).
  [[nodiscard]] ElementLoads Loads(const EvalPoint& at) const;
  /// Calls emit(k, value) for each of its declared Jacobian entries k in order.
  template <class Emit>
  void EmitJacobian(const EvalPoint& at, Emit&& emit) const;
  std::string name_;
  BeamElementData data_;
  int a_, b_;
  bool damped_, rates_in_residual_;
};

}  // namespace shotdyn
