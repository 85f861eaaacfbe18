#include "models/shot/node_inertia.h"

#include "models/shot/state_access.h"

namespace shotdyn {
namespace {

namespace off = node_offset;

/// Gain α [1/s] of the norm-drift term α (1 − |q|²) q in the quaternion kinematics. It acts
/// only along q, so the rotation q/|q| (and every force) is unchanged, while |q| relaxes to 1
/// with time constant 1/(2α), which keeps the drift bounded over long runs. 100 s⁻¹ is slow
/// next to the beam's frequencies (no added stiffness) yet fast next to a firing.
constexpr double kQuatNormGain = 100.0;

}  // namespace

std::string NodeInertia::Name() const { return "inertia of node " + std::to_string(d_.node); }

void NodeInertia::Declare(Footprint& f) const {
  const int n = d_.node;
  f.AddNodeRows(n, off::kPosition, 3);
  f.AddNodeRows(n, off::kVelocity, 3);
  f.AddNodeRows(n, off::kOrientation, 4);
  f.AddNodeRows(n, off::kAngularVelocity, 3);
  // Jacobian: the diagonals ∂(p' − v)/∂p, ∂/∂v and ∂(m v' + …)/∂v, then the q and ω blocks.
  for (int k = 0; k < 3; ++k) {
    f.AddEntry(StateRow(n, off::kPosition, k), StateRow(n, off::kPosition, k));
    f.AddEntry(StateRow(n, off::kPosition, k), StateRow(n, off::kVelocity, k));
    f.AddEntry(StateRow(n, off::kVelocity, k), StateRow(n, off::kVelocity, k));
  }
  const auto q = NodeRows(n, off::kOrientation, 4), w = NodeRows(n, off::kAngularVelocity, 3);
  f.AddBlock(q, q);
  f.AddBlock(q, w);
  f.AddBlock(w, w);
}

void NodeInertia::Residual(const EvalPoint& at, std::span<double> r) const {
  const int n = d_.node;
  const Vec3<double> v = NodeVec3(at.y, n, off::kVelocity), w = NodeVec3(at.y, n, off::kAngularVelocity);
  const Vec3<double> pd = NodeVec3(at.yp, n, off::kPosition), vd = NodeVec3(at.yp, n, off::kVelocity);
  const Vec3<double> wd = NodeVec3(at.yp, n, off::kAngularVelocity);
  const Quat<double> q = NodeQuat(at.y, n), qd = NodeQuat(at.yp, n);
  const double m = d_.mass_kg;
  const Vec3<double>& inertia = d_.inertia_L_kg_m2;
  const Vec3<double> jw = inertia.cwiseProduct(w);
  const Vec3<double> rp = pd - v;
  const Vec3<double> rv = m * vd + d_.c_lin_per_s * m * v;
  const Quat<double> rq = qd - 0.5 * QuatRateMatrix<double>(q) * w - kQuatNormGain * (1.0 - q.squaredNorm()) * q;
  // gyro_factor is 1 except in a test-only variant.
  const Vec3<double> rw = inertia.cwiseProduct(wd) + d_.gyro_factor * w.cross(jw) + d_.c_ang_per_s * jw;
  for (int k = 0; k < 3; ++k) {
    r[static_cast<size_t>(off::kPosition + k)] = rp(k);
    r[static_cast<size_t>(off::kVelocity + k)] = rv(k);
    r[static_cast<size_t>(off::kAngularVelocity + k)] = rw(k);
  }
  for (int k = 0; k < 4; ++k) r[static_cast<size_t>(off::kOrientation + k)] = rq(k);
}

template <class Emit>
void NodeInertia::EmitJacobian(const EvalPoint& at, double cj, Emit&& emit) const {
  const int n = d_.node;
  const Vec3<double> w = NodeVec3(at.y, n, off::kAngularVelocity);
  const Quat<double> q = NodeQuat(at.y, n);
  const double m = d_.mass_kg;
  const Vec3<double>& inertia = d_.inertia_L_kg_m2;
  size_t k_out = 0;
  for (int k = 0; k < 3; ++k) {
    emit(k_out++, cj);
    emit(k_out++, -1.0);
    emit(k_out++, cj * m + d_.c_lin_per_s * m);
  }
  // ∂/∂q of −α (1 − |q|²) q = −α [(1 − |q|²) I − 2 q qᵀ].
  const Eigen::Matrix4d dq = cj * Eigen::Matrix4d::Identity() - 0.5 * QuatRightPureMatrix<double>(w) -
                             kQuatNormGain * ((1.0 - q.squaredNorm()) * Eigen::Matrix4d::Identity() - 2.0 * q * q.transpose());
  const Eigen::Matrix<double, 4, 3> dqw = -0.5 * QuatRateMatrix<double>(q);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) emit(k_out++, dq(i, j));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) emit(k_out++, dqw(i, j));
  // ∂(ω × Iω)/∂ω = [ω]× I − [Iω]×.
  const Mat3<double> i_mat = inertia.asDiagonal();
  const Mat3<double> dww = (cj + d_.c_ang_per_s) * i_mat +
                           d_.gyro_factor * (Skew<double>(w) * i_mat - Skew<double>(Vec3<double>(inertia.cwiseProduct(w))));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) emit(k_out++, dww(i, j));
}

void NodeInertia::Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const {
  EmitJacobian(at, cj, [&](size_t k, double v) { jac[k] = v; });
}

void NodeInertia::AddJacobian(const EvalPoint& at, double cj, std::span<const CscPattern::Index> scatter,
                              std::span<double> values) const {
  EmitJacobian(at, cj, [&](size_t k, double v) { values[static_cast<size_t>(scatter[k])] += v; });
}

}  // namespace shotdyn
