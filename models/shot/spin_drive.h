#pragma once
// SpinDrive: prescribes a node's spin rate about the bore axis x_G with one multiplier λ,
// the driving torque about x_G (docs/theory.md §5):
//   I ω' + … − λ a(q) = 0 on the node's ω rows,   a(q) · ω − Ω(t) = 0 on λ's row,
// where a(q) = R(q)ᵀ e_x is x_G in the node's local axes and Ω(t) the prescribed rate.

#include "lib/io/case_spec.h"
#include "models/shot/contribution.h"

namespace shotdyn {

class SpinDrive final : public Contribution {
 public:
  SpinDrive(std::string name, int node, SpinDriveSpec spec, int lambda);
  [[nodiscard]] std::string Name() const override { return name_; }
  void Declare(Footprint& footprint) const override;
  void Residual(const EvalPoint& at, std::span<double> r) const override;
  void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const override;

  [[nodiscard]] int Node() const { return node_; }
  /// State index of the multiplier λ, the driving torque about x_G [N m].
  [[nodiscard]] int Multiplier() const { return lambda_; }
  /// Prescribed spin rate Ω(t) [rad/s]: linear in t, or interpolated in the table (held
  /// constant outside it).
  [[nodiscard]] double Rate(double t) const;

 private:
  std::string name_;
  int node_;
  SpinDriveSpec spec_;
  int lambda_;
};

}  // namespace shotdyn
