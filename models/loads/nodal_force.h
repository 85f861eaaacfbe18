#pragma once
// A constant force in gun axes G on one node: an end load on a column, or a node's
// weight m g (gravity is one of these per node). Optionally also a constant moment fixed
// in G (space-fixed, not following the node): the node gets m_L = R(q_GL)ᵀ M_G, so this
// part depends on the node's orientation and has the Jacobian ∂(Rᵀ M_G)/∂q (by AD).
// A space-fixed moment has no potential; the force's is −f·p (ShotModel::LoadPotential).

#include <array>

#include "models/loads/autodiff_load.h"

namespace shotdyn {

class ConstantNodalForce final : public AutoDiffLoad<ConstantNodalForce, 1> {
 public:
  ConstantNodalForce(std::string name, int node, const Vec3<double>& f_G, const Vec3<double>& m_G = Vec3<double>::Zero())
      : name_(std::move(name)), node_{node}, f_G_(f_G), m_G_(m_G), has_moment_(!m_G.isZero(0.0)) {}
  [[nodiscard]] std::string Name() const override { return name_; }
  [[nodiscard]] std::span<const int> Nodes() const override { return node_; }

  template <class S>
  void Compute(double /*t*/, const std::array<NodeKinematics<S>, 1>& x, std::array<NodeWrench<S>, 1>& out) const {
    out[0].f_G = f_G_.cast<S>();
    if (has_moment_) out[0].m_L = QuatToMatrix<S>(x[0].q_GL).transpose() * m_G_.cast<S>();
  }
  /// A force alone does not depend on the state: the assembler then adds no pattern entries.
  [[nodiscard]] bool ConstantInState() const override { return !has_moment_; }
  [[nodiscard]] const Vec3<double>& Force_G() const { return f_G_; }
  [[nodiscard]] const Vec3<double>& Moment_G() const { return m_G_; }

 private:
  std::string name_;
  std::array<int, 1> node_;
  Vec3<double> f_G_, m_G_;
  bool has_moment_;
};

}  // namespace shotdyn
