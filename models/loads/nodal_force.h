#pragma once
// A constant force in gun axes G on one node: an end load on a column, or a node's
// weight m g (gravity is one of these per node).

#include <array>

#include "models/loads/load.h"

namespace shotdyn {

class ConstantNodalForce final : public Load {
 public:
  ConstantNodalForce(std::string name, int node, const Vec3<double>& f_G) : name_(std::move(name)), node_{node}, f_G_(f_G) {}
  [[nodiscard]] std::string Name() const override { return name_; }
  [[nodiscard]] std::span<const int> Nodes() const override { return node_; }
  void Evaluate(double /*t*/, std::span<const NodeKinematics<double>> /*x*/, std::span<NodeWrench<double>> out) const override {
    out[0].f_G = f_G_;
    out[0].m_L.setZero();
  }
  void Jacobian(double /*t*/, std::span<const NodeKinematics<double>> /*x*/, Eigen::Ref<Eigen::MatrixXd> jac) const override {
    jac.setZero();
  }
  [[nodiscard]] bool ConstantInState() const override { return true; }
  [[nodiscard]] const Vec3<double>& Force_G() const { return f_G_; }

 private:
  std::string name_;
  std::array<int, 1> node_;
  Vec3<double> f_G_;
};

}  // namespace shotdyn
