#include "models/shot/diagnostics.h"

#include <cmath>

namespace shotdyn {

Vec3<double> NodePosition(std::span<const double> y, int n) {
  const double* p = y.data() + kNodeStateSize * n + node_offset::kPosition;
  return {p[0], p[1], p[2]};
}
Vec3<double> NodeVelocity(std::span<const double> y, int n) {
  const double* p = y.data() + kNodeStateSize * n + node_offset::kVelocity;
  return {p[0], p[1], p[2]};
}
Quat<double> NodeOrientation(std::span<const double> y, int n) {
  const double* p = y.data() + kNodeStateSize * n + node_offset::kOrientation;
  return {p[0], p[1], p[2], p[3]};
}
static Vec3<double> NodeRate(std::span<const double> y, int n) {
  const double* p = y.data() + kNodeStateSize * n + node_offset::kAngularVelocity;
  return {p[0], p[1], p[2]};
}

ShotInvariants ComputeInvariants(const ShotModel& model, std::span<const double> y) {
  ShotInvariants inv;
  double mass = 0.0;
  for (int n = 0; n < model.NodeCount(); ++n) {
    const MeshNode& node = model.Node(n);
    const Vec3<double> p = NodePosition(y, n), v = NodeVelocity(y, n), w = NodeRate(y, n);
    const Quat<double> q = NodeOrientation(y, n);
    const Vec3<double> jw = node.inertia_L_kg_m2.cwiseProduct(w);
    inv.kinetic_energy_j += 0.5 * node.mass_kg * v.squaredNorm() + 0.5 * w.dot(jw);
    inv.linear_momentum_G += node.mass_kg * v;
    inv.angular_momentum_G += p.cross(node.mass_kg * v) + QuatToMatrix<double>(q) * jw;
    inv.cg_G += node.mass_kg * p;
    mass += node.mass_kg;
    inv.max_quaternion_drift = std::max(inv.max_quaternion_drift, std::abs(q.norm() - 1.0));
  }
  inv.cg_G /= mass;
  inv.potential_energy_j = model.PotentialEnergy(y);
  inv.load_potential_j = model.LoadPotential(y);
  return inv;
}

double NodeSpinRate(std::span<const double> y, int n) {
  return QuatToMatrix<double>(NodeOrientation(y, n)).row(0).dot(NodeRate(y, n));
}

double NodeSpinAngle(const ShotModel& model, std::span<const double> y, int n) {
  const Quat<double> rel =
      QuatMultiply<double>(NodeOrientation(y, n), QuatConjugate<double>(model.Node(n).q0_GL));
  return 2.0 * std::atan2(rel(1), rel(0));  // swing–twist: twist about x_G
}

Mat3<double> SpinAxes(double phi) {
  Mat3<double> t;
  t << 1, 0, 0, 0, std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi);
  return t;
}

}  // namespace shotdyn
