#pragma once
// ParameterDual: a dual number with one derivative direction, for forward-mode AD of a load
// in one of its parameters (a sensitivity's ∂W/∂p, models/sensitivity/), with the nodes'
// state held constant.

#include <array>
#include <span>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "models/loads/load.h"

namespace shotdyn {

using ParameterDual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

/// v with derivative dv.
inline ParameterDual ParameterVariable(double v, double dv) {
  return ParameterDual(v, Eigen::Matrix<double, 1, 1>::Constant(dv));
}

inline ParameterDual ParameterConstant(double v) { return ParameterVariable(v, 0.0); }

/// The derivative part (0 for a component left at its default, whose derivative vector is empty).
inline double ParameterDerivative(const ParameterDual& v) {
  return v.derivatives().size() == 0 ? 0.0 : v.derivatives()(0);
}

/// The states of K nodes as constants.
template <size_t K>
std::array<NodeKinematics<ParameterDual>, K> ConstantKinematics(std::span<const NodeKinematics<double>> x) {
  std::array<NodeKinematics<ParameterDual>, K> xd;
  for (size_t n = 0; n < K; ++n) {
    for (int k = 0; k < 3; ++k) {
      xd[n].p_GN_G(k) = ParameterConstant(x[n].p_GN_G(k));
      xd[n].v_GN_G(k) = ParameterConstant(x[n].v_GN_G(k));
      xd[n].w_GN_L(k) = ParameterConstant(x[n].w_GN_L(k));
    }
    for (int k = 0; k < 4; ++k) xd[n].q_GL(k) = ParameterConstant(x[n].q_GL(k));
  }
  return xd;
}

/// out[n] = step × the derivative part of w[n].
template <size_t K>
void ScaledDerivative(const std::array<NodeWrench<ParameterDual>, K>& w, double step, std::span<NodeWrench<double>> out) {
  for (size_t n = 0; n < K; ++n)
    for (int k = 0; k < 3; ++k) {
      out[n].f_G(k) = step * ParameterDerivative(w[n].f_G(k));
      out[n].m_L(k) = step * ParameterDerivative(w[n].m_L(k));
    }
}

}  // namespace shotdyn
