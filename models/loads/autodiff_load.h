#pragma once
// AutoDiffLoad<Derived, K>: a Load on K nodes written once as a template
//
//   template <class S> void Compute(double t, const std::array<NodeKinematics<S>, K>& x,
//                                   std::array<NodeWrench<S>, K>& out) const;
//
// evaluated with S = double for the residual and with forward-mode AD (fixed-size
// derivative vectors of 13 K entries: no allocation) for the exact Jacobian.

#include <array>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "models/loads/load.h"

namespace shotdyn {

template <class Derived, int K>
class AutoDiffLoad : public Load {
 public:
  static constexpr int kNodes = K;
  using Derivatives = Eigen::Matrix<double, kLoadStateSize * K, 1>;
  using Ad = Eigen::AutoDiffScalar<Derivatives>;

  void Evaluate(double t, std::span<const NodeKinematics<double>> x, std::span<NodeWrench<double>> out) const final {
    std::array<NodeKinematics<double>, K> xs;
    std::array<NodeWrench<double>, K> ws;
    for (int n = 0; n < K; ++n) xs[static_cast<size_t>(n)] = x[static_cast<size_t>(n)];
    static_cast<const Derived&>(*this).Compute(t, xs, ws);
    for (int n = 0; n < K; ++n) out[static_cast<size_t>(n)] = ws[static_cast<size_t>(n)];
  }

  void Jacobian(double t, std::span<const NodeKinematics<double>> x, Eigen::Ref<Eigen::MatrixXd> jac) const final {
    std::array<NodeKinematics<Ad>, K> xs;
    for (int n = 0; n < K; ++n) {
      const auto& xn = x[static_cast<size_t>(n)];
      auto& a = xs[static_cast<size_t>(n)];
      const int c0 = kLoadStateSize * n;
      for (int k = 0; k < 3; ++k) {
        a.p_GN_G(k) = Ad(xn.p_GN_G(k), kLoadStateSize * K, c0 + k);
        a.v_GN_G(k) = Ad(xn.v_GN_G(k), kLoadStateSize * K, c0 + 3 + k);
        a.w_GN_L(k) = Ad(xn.w_GN_L(k), kLoadStateSize * K, c0 + 10 + k);
      }
      for (int k = 0; k < 4; ++k) a.q_GL(k) = Ad(xn.q_GL(k), kLoadStateSize * K, c0 + 6 + k);
    }
    std::array<NodeWrench<Ad>, K> ws;
    static_cast<const Derived&>(*this).Compute(t, xs, ws);
    for (int n = 0; n < K; ++n)
      for (int k = 0; k < 3; ++k) {
        jac.row(6 * n + k) = Row(ws[static_cast<size_t>(n)].f_G(k));
        jac.row(6 * n + 3 + k) = Row(ws[static_cast<size_t>(n)].m_L(k));
      }
  }

 private:
  static Eigen::Matrix<double, 1, kLoadStateSize * K> Row(const Ad& v) {
    // A component the load leaves at its zero default has an empty derivative vector.
    if (v.derivatives().size() == 0) return Eigen::Matrix<double, 1, kLoadStateSize * K>::Zero();
    return v.derivatives().transpose();
  }
};

}  // namespace shotdyn
