#pragma once
// Hand-written reverse mode of ElementDeformationReduced: the generalised elastic
// force g_z = ∂U/∂z of U = ½ dᵀ K d in one forward and one backward sweep.
// Templated on the scalar, so forward-mode AD over it (11 directions) gives the
// exact element stiffness ∂g_z/∂z = Bᵀ K B + Σ_k (K d)_k H_k ("forward over
// reverse") at a fraction of the cost of nested forward-mode AD. Each adjoint
// step is the transpose of the linearisation of the matching forward step;
// tests/models/beam_element_test.cpp checks the result against the nested AD path
// and finite differences.

#include <Eigen/Core>

#include "lib/math/rotation.h"
#include "models/beam/beam_element.h"

namespace shotdyn::adjoint {

/// L(a) with a ⊗ b = L(a) b.
template <class S>
Eigen::Matrix<S, 4, 4> LeftMatrix(const Quat<S>& a) {
  Eigen::Matrix<S, 4, 4> m;
  m << a(0), -a(1), -a(2), -a(3),
       a(1),  a(0), -a(3),  a(2),
       a(2),  a(3),  a(0), -a(1),
       a(3), -a(2),  a(1),  a(0);
  return m;
}

/// R(b) with a ⊗ b = R(b) a.
template <class S>
Eigen::Matrix<S, 4, 4> RightMatrix(const Quat<S>& b) {
  Eigen::Matrix<S, 4, 4> m;
  m << b(0), -b(1), -b(2), -b(3),
       b(1),  b(0),  b(3), -b(2),
       b(2), -b(3),  b(0),  b(1),
       b(3),  b(2), -b(1),  b(0);
  return m;
}

/// ∂x/∂q of x = QuatUnitXAxis(q) (3×4).
template <class S>
Eigen::Matrix<S, 3, 4> UnitXAxisJacobian(const Quat<S>& q) {
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix<S, 3, 4> jx;
  jx << S(0), S(0), S(-4) * y, S(-4) * z,
        S(2) * z, S(2) * y, S(2) * x, S(2) * w,
        S(-2) * y, S(2) * z, S(-2) * w, S(2) * x;
  return jx;
}

/// Adjoint of u = r / |r| given u and 1/|r|: r̄ = (ū − u (u·ū)) / |r|.
template <class S, int N>
Eigen::Matrix<S, N, 1> NormalizeAdjoint(const Eigen::Matrix<S, N, 1>& u, const S& inv_norm,
                                        const Eigen::Matrix<S, N, 1>& u_bar) {
  return (u_bar - u * u.dot(u_bar)) * inv_norm;
}

/// Returns g_z = Bᵀ (K d + s_extra) with B = ∂d/∂z, i.e. ∂(½ dᵀ K d)/∂z plus the work of an
/// extra local stress s_extra (the damping stress β K ḋ; null = none), for z = [chord, q_A, q_B]
/// (11 values); also d.
template <class S>
Eigen::Matrix<S, kReducedStateSize, 1> GeneralisedElasticForce(
    const BeamElementData& e, const Eigen::Matrix<S, kReducedStateSize, 1>& z,
    Eigen::Matrix<S, kElementDeformationSize, 1>* d_out,
    const Eigen::Matrix<S, kElementDeformationSize, 1>* s_extra = nullptr) {
  using std::sqrt;
  using Q = Quat<S>;
  using V = Vec3<S>;
  // Forward sweep (as ElementDeformationReduced), keeping the intermediates.
  const V chord = z.template segment<3>(0);
  const Q qa_raw = z.template segment<4>(3), qb_raw = z.template segment<4>(7);
  const S ia = S(1) / sqrt(qa_raw.squaredNorm()), ib = S(1) / sqrt(qb_raw.squaredNorm());
  const Q qa = qa_raw * ia, qb = qb_raw * ib;
  const Q ca = e.c_a.cast<S>(), cb = e.c_b.cast<S>();
  const Q ea = QuatMultiply<S>(qa, ca);
  Q eb = QuatMultiply<S>(qb, cb);
  const S flip = ea.dot(eb) < S(0) ? S(-1) : S(1);
  eb = eb * flip;
  const Q m_raw = ea + eb;
  const S im = S(1) / sqrt(m_raw.squaredNorm());
  const Q qm = m_raw * im;
  const V xm = QuatUnitXAxis<S>(qm);
  const S length = sqrt(chord.squaredNorm());
  const S il = S(1) / length;
  const V xc = chord * il;
  const V cr(xm(1) * xc(2) - xm(2) * xc(1), xm(2) * xc(0) - xm(0) * xc(2), xm(0) * xc(1) - xm(1) * xc(0));
  const Q n_raw(S(1) + xm.dot(xc), cr(0), cr(1), cr(2));
  const S in = S(1) / sqrt(n_raw.squaredNorm());
  const Q qn = n_raw * in;
  const Q qge = QuatMultiply<S>(qn, qm);
  const Q qgc = QuatConjugate<S>(qge);
  const Q ra = QuatMultiply<S>(qgc, ea), rb = QuatMultiply<S>(qgc, eb);
  const S sa = ra(0) < S(0) ? S(-2) : S(2), sb = rb(0) < S(0) ? S(-2) : S(2);
  Eigen::Matrix<S, kElementDeformationSize, 1> d;
  d(0) = length - S(e.stiffness.length_m);
  d.template segment<3>(1) = ra.template tail<3>() * sa;
  d.template segment<3>(4) = rb.template tail<3>() * sb;
  if (d_out) *d_out = d;
  Eigen::Matrix<S, kElementDeformationSize, 1> s = e.k_local.cast<S>() * d;
  if (s_extra) s += *s_extra;

  // Backward sweep of φ = sᵀ d (s held): ∂φ/∂z = Bᵀ s = ∂U/∂z.
  const S length_bar = s(0);
  Q ra_bar(S(0), s(1) * sa, s(2) * sa, s(3) * sa), rb_bar(S(0), s(4) * sb, s(5) * sb, s(6) * sb);
  // r = qgc ⊗ e:  qgc̄ += R(e)ᵀ r̄,  ē += L(qgc)ᵀ r̄.
  const Q qgc_bar = RightMatrix<S>(ea).transpose() * ra_bar + RightMatrix<S>(eb).transpose() * rb_bar;
  const Eigen::Matrix<S, 4, 4> lgc_t = LeftMatrix<S>(qgc).transpose();
  Q ea_bar = lgc_t * ra_bar, eb_bar = lgc_t * rb_bar;
  const Q qge_bar = QuatConjugate<S>(qgc_bar);  // conj is self-adjoint
  // qge = qn ⊗ qm.
  const Q qn_bar = RightMatrix<S>(qm).transpose() * qge_bar;
  Q qm_bar = LeftMatrix<S>(qn).transpose() * qge_bar;
  const Q n_bar = NormalizeAdjoint<S, 4>(qn, in, qn_bar);
  // n_raw = (1 + xm·xc, xm × xc).
  const V v_bar = n_bar.template tail<3>();
  V xm_bar = xc * n_bar(0), xc_bar = xm * n_bar(0);
  xm_bar += V(xc(1) * v_bar(2) - xc(2) * v_bar(1), xc(2) * v_bar(0) - xc(0) * v_bar(2),
              xc(0) * v_bar(1) - xc(1) * v_bar(0));  // xc × v̄
  xc_bar += V(v_bar(1) * xm(2) - v_bar(2) * xm(1), v_bar(2) * xm(0) - v_bar(0) * xm(2),
              v_bar(0) * xm(1) - v_bar(1) * xm(0));  // v̄ × xm
  // xc = chord / |chord|, length = |chord|.
  const V chord_bar = NormalizeAdjoint<S, 3>(xc, il, xc_bar) + xc * length_bar;
  // xm = UnitX(qm).
  qm_bar += UnitXAxisJacobian<S>(qm).transpose() * xm_bar;
  const Q m_bar = NormalizeAdjoint<S, 4>(qm, im, qm_bar);
  ea_bar += m_bar;
  eb_bar += m_bar;
  // e = q ⊗ c (c constant), with the hemisphere flip on B.
  const Q qa_bar = RightMatrix<S>(ca).transpose() * ea_bar;
  const Q qb_bar = RightMatrix<S>(cb).transpose() * (eb_bar * flip);
  Eigen::Matrix<S, kReducedStateSize, 1> g;
  g.template segment<3>(0) = chord_bar;
  g.template segment<4>(3) = NormalizeAdjoint<S, 4>(qa, ia, qa_bar);
  g.template segment<4>(7) = NormalizeAdjoint<S, 4>(qb, ib, qb_bar);
  return g;
}

}  // namespace shotdyn::adjoint
