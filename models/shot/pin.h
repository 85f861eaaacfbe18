#pragma once
// Pin: holds some components of a node's position at a target (docs/theory.md §5).
//   constraint: stabilised index-2 (GGL) form with two multipliers per held component k,
//     p_k' − v_k + μ = 0,  m v_k' + … − λ = 0,  v_k = 0 (λ's row),  p_k − target_k = 0 (μ's row);
//   penalty: a spring and dashpot, + K (p_k − target_k) + C v_k on the v_k row.

#include <vector>

#include "models/shot/contribution.h"

namespace shotdyn {

struct PinData {
  std::string name;             ///< for messages, e.g. "pin[0] at rod.node[0]"
  int node = 0;
  std::vector<int> components;  ///< 0 = x, 1 = y, 2 = z
  Vec3<double> target = Vec3<double>::Zero();
  bool constraint = true;
  double stiffness_n_m = 0.0, damping_n_s_m = 0.0;  ///< penalty only (resolved: never the 0 default)
  int lambda0 = 0, mu0 = 0;  ///< first multiplier indices (constraint only)
};

class Pin final : public Contribution {
 public:
  explicit Pin(PinData data) : d_(std::move(data)) {}
  [[nodiscard]] std::string Name() const override { return d_.name; }
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const override;
  /// The penalty spring's ½ K (p_k − target_k)²; 0 for a constraint.
  void AddStoredEnergy(std::span<const double> y, double& u_j) const override;
  [[nodiscard]] const PinData& Data() const { return d_; }

 private:
  PinData d_;
};

}  // namespace shotdyn
