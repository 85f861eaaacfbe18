#pragma once
// Hand-written reverse mode of the part-interface link's deformation map δ(z)
// (models/loads/part_interface_deformation.h): the generalised force g = Bᵀ s, B = ∂δ/∂z,
// for a seed s = ∂U/∂δ (plus damping) in one forward and one backward sweep, a few times
// the cost of δ itself instead of the 18 directions of a forward-AD B. Templated on the
// scalar, so AutoDiffLoad's forward-mode AD over it gives the exact Jacobian. Each adjoint
// step is the transpose of the linearisation of the matching forward step, on the same
// branch (sign alignment of q_b, hemisphere of ρ) as the forward sweep took;
// tests/models/part_interface_test.cpp checks g against Bᵀ s from forward AD.

#include <cmath>

#include <Eigen/Core>

#include "lib/math/rotation.h"
#include "models/beam/beam_element_adjoint.h"
#include "models/loads/part_interface_deformation.h"

namespace shotdyn::adjoint {

/// ∂(aᵀ R(q) b)/∂q for R = QuatToMatrix(q), q not necessarily unit: R = Q(q)/|q|² with
/// Q(q) b = (q₀² − r·r) b + 2 r (r·b) + 2 q₀ r × b (q = (q₀, r)) quadratic, so with h = (∂(Q b)/∂q)ᵀ a
/// and qᵀh = 2 aᵀ Q b (Euler), the gradient is (h − q (q·h)/|q|²)/|q|² (R is scale-invariant).
template <class S>
Quat<S> RotationBilinearGradient(const Quat<S>& q, const Vec3<S>& a, const Vec3<S>& b) {
  const S q0 = q(0);
  const Vec3<S> r = q.template tail<3>();
  const S rb = r.dot(b), ra = r.dot(a), ba = b.dot(a);
  const Vec3<S> r_x_b(r(1) * b(2) - r(2) * b(1), r(2) * b(0) - r(0) * b(2), r(0) * b(1) - r(1) * b(0));
  const Vec3<S> b_x_a(b(1) * a(2) - b(2) * a(1), b(2) * a(0) - b(0) * a(2), b(0) * a(1) - b(1) * a(0));
  Quat<S> h;
  h(0) = S(2) * (q0 * ba + r_x_b.dot(a));
  h.template tail<3>() = (a * rb + b * ra - r * ba + b_x_a * q0) * S(2);
  const S inv_n2 = S(1) / q.squaredNorm();
  return (h - q * (q.dot(h) * inv_n2)) * inv_n2;
}

/// The forward sweep of δ(z) with its intermediates kept (constructor), and the backward
/// sweep g = Bᵀ s for any seed s (GeneralisedForce).
template <class S>
class LinkDeformationTape {
 public:
  using Reduced = part_interface::Reduced<S>;
  using Deformations = part_interface::Deformations<S>;

  LinkDeformationTape(const InterfaceLinkData& data, const Reduced& z)
      : LinkDeformationTape(data, part_interface::ReferenceOf<S>(data), z) {}
  /// With the reference data d0_L, c_i given in S (part_interface::LinkReference).
  LinkDeformationTape(const InterfaceLinkData& data, const part_interface::LinkReference<S>& ref, const Reduced& z)
      : data_(data), c_i_(ref.c_i) {
    using std::sqrt;
    // As part_interface::LinkDeformation, step by step.
    c_ = z.template segment<3>(3);
    const Quat<S> qi_raw = z.template segment<4>(6), qa_raw = z.template segment<4>(10), qb_raw = z.template segment<4>(14);
    inv_i_ = S(1) / sqrt(qi_raw.squaredNorm());
    inv_a_ = S(1) / sqrt(qa_raw.squaredNorm());
    inv_b_ = S(1) / sqrt(qb_raw.squaredNorm());
    qi_ = qi_raw * inv_i_;
    qa_ = qa_raw * inv_a_;
    qb_ = qb_raw * inv_b_;
    // q_O = nlerp(q_a, ±q_b; ξ).
    flip_b_ = part_interface::Value(qa_.dot(qb_)) < 0.0;
    const Quat<S> qb_aligned = flip_b_ ? Quat<S>(-qb_) : qb_;
    const Quat<S> m = qa_ * S(1.0 - data_.xi) + qb_aligned * S(data_.xi);
    inv_o_ = S(1) / sqrt(m.squaredNorm());
    qo_ = m * inv_o_;
    // p_O − p_a = h₀₁ c + |c| (h₁₀ t_a + h₁₁ t_b).
    h_ = part_interface::OuterPointWeights(data_.xi);
    lc_ = sqrt(c_.squaredNorm());
    tangents_ = QuatUnitXAxis<S>(qa_) * S(h_.h10) + QuatUnitXAxis<S>(qb_) * S(h_.h11);
    const Vec3<S> r = c_ * S(h_.h01) + tangents_ * lc_;
    // Δ = R(q_O)ᵀ (d_ia − r) − d0.
    r_o_ = QuatToMatrix<S>(qo_);
    w_ = Vec3<S>(z.template segment<3>(0)) - r;
    delta_.template head<3>() = r_o_.transpose() * w_ - ref.d0_L;
    // ρ = ±q_O* ⊗ (q_i ⊗ c_i), φ = 2 atan2(ρ_x, ρ_w).
    e_i_ = QuatMultiply<S>(qi_, c_i_);
    rho_ = QuatMultiply<S>(QuatConjugate<S>(qo_), e_i_);
    flip_rho_ = part_interface::Value(rho_(0)) < 0.0;
    if (flip_rho_) rho_ = -rho_;
    delta_(3) = S(2.0) * part_interface::TwistAtan2<S>(rho_(1), rho_(0));
  }

  /// δ = [Δ_x, Δ_y, Δ_z, φ].
  [[nodiscard]] const Deformations& Deformation() const { return delta_; }

  /// g = Bᵀ s = ∂(sᵀ δ)/∂z with s held.
  [[nodiscard]] Reduced GeneralisedForce(const Deformations& s) const {
    // φ = 2 atan2(ρ₁, ρ₀): ∂φ/∂ρ₀ = −2 ρ₁/(ρ₀² + ρ₁²), ∂φ/∂ρ₁ = 2 ρ₀/(ρ₀² + ρ₁²); then the flip.
    const S k = S(2) * s(3) / (rho_(0) * rho_(0) + rho_(1) * rho_(1));
    Quat<S> rho_bar(-k * rho_(1), k * rho_(0), S(0), S(0));
    if (flip_rho_) rho_bar = -rho_bar;
    // ρ = q_O* ⊗ e_i:  q̄_O* = R(e_i)ᵀ ρ̄,  ē_i = L(q_O*)ᵀ ρ̄; e_i = q_i ⊗ c_i (c_i constant).
    Quat<S> qo_bar = QuatConjugate<S>(Quat<S>(RightMatrix<S>(e_i_).transpose() * rho_bar));  // conj is self-adjoint
    const Quat<S> ei_bar = LeftMatrix<S>(QuatConjugate<S>(qo_)).transpose() * rho_bar;
    const Quat<S> qi_bar = RightMatrix<S>(c_i_).transpose() * ei_bar;

    // Δ = R(q_O)ᵀ w:  w̄ = R(q_O) Δ̄,  q̄_O += ∂(wᵀ R(q_O) Δ̄)/∂q_O.
    const Vec3<S> delta_bar = s.template head<3>();
    const Vec3<S> w_bar = r_o_ * delta_bar;
    qo_bar += RotationBilinearGradient<S>(qo_, w_, delta_bar);
    // w = d_ia − r, r = h₀₁ c + |c| (h₁₀ t_a + h₁₁ t_b).
    const Vec3<S> r_bar = -w_bar;
    const Vec3<S> c_bar = r_bar * S(h_.h01) + c_ * (tangents_.dot(r_bar) / lc_);
    Quat<S> qa_bar = UnitXAxisJacobian<S>(qa_).transpose() * (r_bar * (S(h_.h10) * lc_));
    Quat<S> qb_bar = UnitXAxisJacobian<S>(qb_).transpose() * (r_bar * (S(h_.h11) * lc_));
    // q_O = m/|m|, m = (1 − ξ) q_a + ξ (±q_b).
    const Quat<S> m_bar = NormalizeAdjoint<S, 4>(qo_, inv_o_, qo_bar);
    qa_bar += m_bar * S(1.0 - data_.xi);
    qb_bar += m_bar * S(flip_b_ ? -data_.xi : data_.xi);

    Reduced g;
    g.template segment<3>(0) = w_bar;
    g.template segment<3>(3) = c_bar;
    g.template segment<4>(6) = NormalizeAdjoint<S, 4>(qi_, inv_i_, qi_bar);
    g.template segment<4>(10) = NormalizeAdjoint<S, 4>(qa_, inv_a_, qa_bar);
    g.template segment<4>(14) = NormalizeAdjoint<S, 4>(qb_, inv_b_, qb_bar);
    return g;
  }

 private:
  const InterfaceLinkData& data_;
  Quat<S> c_i_;
  Vec3<S> c_, tangents_, w_;
  Quat<S> qi_, qa_, qb_, qo_, e_i_, rho_;
  S inv_i_, inv_a_, inv_b_, inv_o_, lc_;
  part_interface::HermiteWeights h_{};
  Mat3<S> r_o_;
  bool flip_b_ = false, flip_rho_ = false;
  Deformations delta_;
};

}  // namespace shotdyn::adjoint
