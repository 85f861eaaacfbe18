#pragma once
// NodeInertia: the rows every node carries on its own (docs/theory.md §2):
//   p' − v                                               (kinematics, 3)
//   m v' + c m v                                         (translational inertia and nodal damping, 3)
//   q' − ½ q ⊗ (0, ω) − α (1 − |q|²) q                   (quaternion kinematics with norm relaxation, 4)
//   I ω' + ω × I ω + c I ω                               (Euler's equations in principal axes, eq. 5; 3)
// Forces and moments of the other contributions are subtracted from the v and ω rows.

#include "models/shot/contribution.h"

namespace shotdyn {

struct NodeInertiaData {
  int node = 0;
  double mass_kg = 0.0;
  Vec3<double> inertia_L_kg_m2 = Vec3<double>::Zero();
  double c_lin_per_s = 0.0;  ///< nodal damping per unit mass [1/s]
  double c_ang_per_s = 0.0;  ///< nodal damping per unit inertia [1/s]
  double gyro_factor = 1.0;  ///< RunSpec::test_only_gyroscopic_factor (1 = physics)
};

class NodeInertia final : public Contribution {
 public:
  explicit NodeInertia(const NodeInertiaData& data) : d_(data) {}
  [[nodiscard]] std::string Name() const override;
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const override;
  /// Adds its values straight into the global values (no local copy).
  void AddJacobian(const EvalPoint& at, double cj, std::span<const CscPattern::Index> scatter,
                   std::span<double> values) const override;

 private:
  /// Calls emit(k, value) for each of its declared Jacobian entries k in order.
  template <class Emit>
  void EmitJacobian(const EvalPoint& at, double cj, Emit&& emit) const;
  NodeInertiaData d_;
};

}  // namespace shotdyn
