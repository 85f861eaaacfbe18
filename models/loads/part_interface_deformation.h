#pragma once
// The deformation map of one part-interface link, δ(z) = [Δ_x, Δ_y, Δ_z, φ] of the reduced
// variables z (docs/theory.md, "Part interfaces"), templated on the scalar so it can be
// evaluated in double, along one direction with a dual number (the deformation rate), or
// with full forward-mode AD (the reference B = ∂δ/∂z of the tests). Its hand-written reverse
// mode is models/loads/part_interface_adjoint.h.

#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "lib/math/rotation.h"
#include "models/beam/element_curve.h"
#include "models/loads/load.h"
#include "models/loads/part_interface.h"

namespace shotdyn::part_interface {

// Reduced variables of a link: z = [p_i − p_a (3), c = p_b − p_a (3), q_i, q_a, q_b (12)].
// The deformations depend on the positions only through these differences (translation
// invariance), so ∂/∂p_i = ∂/∂z₀, ∂/∂p_b = ∂/∂z₁, ∂/∂p_a = −∂/∂z₀ − ∂/∂z₁: Σ forces = 0 by construction.
inline constexpr int kReducedSize = 18;
template <class S>
using Reduced = Eigen::Matrix<S, kReducedSize, 1>;
template <class S>
using Deformations = Eigen::Matrix<S, 4, 1>;

/// The double value of a scalar, through any nesting of AutoDiffScalar (branch decisions).
using shotdyn::ScalarValue;
template <class T>
double Value(const T& x) {
  return ScalarValue(x);
}

/// z of the link's nodes [inner, outer a, outer b].
template <class S>
Reduced<S> ReducedState(const std::array<NodeKinematics<S>, 3>& x) {
  Reduced<S> z;
  z.template segment<3>(0) = x[0].p_GN_G - x[1].p_GN_G;
  z.template segment<3>(3) = x[2].p_GN_G - x[1].p_GN_G;
  for (size_t n = 0; n < 3; ++n) z.template segment<4>(6 + 4 * static_cast<int>(n)) = x[n].q_GL;
  return z;
}

/// ż = [v_i − v_a, v_b − v_a, ½ Ξ(q_k) ω_k].
template <class S>
Reduced<S> ReducedRate(const std::array<NodeKinematics<S>, 3>& x) {
  Reduced<S> zdot;
  zdot.template segment<3>(0) = x[0].v_GN_G - x[1].v_GN_G;
  zdot.template segment<3>(3) = x[2].v_GN_G - x[1].v_GN_G;
  for (size_t n = 0; n < 3; ++n)
    zdot.template segment<4>(6 + 4 * static_cast<int>(n)) = QuatRateMatrix<S>(x[n].q_GL) * x[n].w_GN_L * S(0.5);
  return zdot;
}

// The outer part's material point and frame at the link's ξ: its element's centreline
// (models/beam/element_curve.h); linear interpolation instead locks a stiff interface on
// non-matching meshes (docs/theory.md).
using shotdyn::HermiteWeights;
inline HermiteWeights OuterPointWeights(double xi) { return ElementCurveWeights(xi); }
template <class T>
Vec3<T> OuterPoint(double xi, const Vec3<T>& c, const Quat<T>& qa_unit, const Quat<T>& qb_unit) {
  return ElementCurvePoint<T>(xi, c, qa_unit, qb_unit);
}
template <class T>
Quat<T> OuterFrame(double xi, const Quat<T>& qa_unit, const Quat<T>& qb_unit) {
  return ElementCurveFrame<T>(xi, qa_unit, qb_unit);
}

/// Dual numbers with one direction over double, nested to any depth (the run's rate dual
/// over double, a reference derivative's P and its rate dual over P).
template <class T>
struct IsOneDirectionDual : std::is_same<T, double> {};
template <class U>
struct IsOneDirectionDual<Eigen::AutoDiffScalar<Eigen::Matrix<U, 1, 1>>> : IsOneDirectionDual<U> {};

/// atan2 of the twist. Any scalar but a one-direction dual: std::atan2, Eigen's for AD.
template <class T>
  requires(!IsOneDirectionDual<T>::value)
auto TwistAtan2(const T& y, const T& x) {
  using std::atan2;
  return atan2(y, x);
}
/// A one-direction dual: Eigen's formula (value atan2 of the values, derivative
/// (y' x − y x')/(x² + y²), the same operations), keeping the fixed-size derivative that
/// Eigen's makes dynamic (a heap allocation for each, and for every operation after it).
template <class T>
  requires(IsOneDirectionDual<T>::value)
T TwistAtan2(const T& y, const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return std::atan2(y, x);
  } else {
    using U = typename T::Scalar;
    const U squared_hypot = y.value() * y.value() + x.value() * x.value();
    return T(TwistAtan2<U>(y.value(), x.value()),
             (y.derivatives() * x.value() - y.value() * x.derivatives()) / squared_hypot);
  }
}

/// The link's reference data d0_L and c_i in the scalar S: in a run, the constants of
/// InterfaceLinkData cast (ReferenceOf); for a sensitivity to the reference geometry (a bow,
/// models/sensitivity/bow_tangent.h), carrying their derivative in the parameter.
template <class S>
struct LinkReference {
  Vec3<S> d0_L;
  Quat<S> c_i;
};
template <class S>
LinkReference<S> ReferenceOf(const InterfaceLinkData& data) {
  return {data.d0_L.template cast<S>(), data.c_i.template cast<S>()};
}

/// [Δ_x, Δ_y, Δ_z, φ] of the link (part_interface.h, and docs/theory.md "Part interfaces").
template <class T>
Deformations<T> LinkDeformation(const InterfaceLinkData& data, const LinkReference<T>& ref, const Vec3<T>& d_ia,
                                const Vec3<T>& c, const Quat<T>& q_i, const Quat<T>& q_a, const Quat<T>& q_b) {
  const Quat<T> qa = QuatNormalized<T>(q_a), qb = QuatNormalized<T>(q_b);
  const Quat<T> q_o = OuterFrame<T>(data.xi, qa, qb);
  Deformations<T> out;
  out.template head<3>() = QuatToMatrix<T>(q_o).transpose() * (d_ia - OuterPoint<T>(data.xi, c, qa, qb)) - ref.d0_L;
  // Relative rotation of the inner node from its reference, in the outer's current axes:
  // identity at the reference and under any common rigid rotation.
  Quat<T> rho = QuatMultiply<T>(QuatConjugate<T>(q_o), QuatMultiply<T>(QuatNormalized<T>(q_i), ref.c_i));
  if (Value(rho(0)) < 0.0) rho = -rho;
  out(3) = T(2.0) * TwistAtan2<T>(rho(1), rho(0));  // swing–twist: the twist about x_O
  return out;
}

template <class T>
Deformations<T> LinkDeformation(const InterfaceLinkData& data, const Vec3<T>& d_ia, const Vec3<T>& c,
                                const Quat<T>& q_i, const Quat<T>& q_a, const Quat<T>& q_b) {
  return LinkDeformation<T>(data, ReferenceOf<T>(data), d_ia, c, q_i, q_a, q_b);
}

template <class T>
Deformations<T> LinkDeformation(const InterfaceLinkData& data, const LinkReference<T>& ref, const Reduced<T>& z) {
  return LinkDeformation<T>(data, ref, Vec3<T>(z.template segment<3>(0)), Vec3<T>(z.template segment<3>(3)),
                            Quat<T>(z.template segment<4>(6)), Quat<T>(z.template segment<4>(10)),
                            Quat<T>(z.template segment<4>(14)));
}

template <class T>
Deformations<T> LinkDeformation(const InterfaceLinkData& data, const Reduced<T>& z) {
  return LinkDeformation<T>(data, ReferenceOf<T>(data), z);
}

/// δ̇ = B ż as one directional derivative of δ(z) along ż (a dual number, not the 18 columns of B).
template <class S>
Deformations<S> DeformationRate(const InterfaceLinkData& data, const LinkReference<S>& ref, const Reduced<S>& z,
                                const Reduced<S>& zdot) {
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<S, 1, 1>>;
  Reduced<Dual> z_dual;
  for (int j = 0; j < kReducedSize; ++j) z_dual(j) = Dual(z(j), Eigen::Matrix<S, 1, 1>(zdot(j)));
  const LinkReference<Dual> ref_dual{ref.d0_L.template cast<Dual>(), ref.c_i.template cast<Dual>()};
  const Deformations<Dual> d = LinkDeformation<Dual>(data, ref_dual, z_dual);
  Deformations<S> rate;
  for (int k = 0; k < 4; ++k) rate(k) = d(k).derivatives()(0);
  return rate;
}

template <class S>
Deformations<S> DeformationRate(const InterfaceLinkData& data, const Reduced<S>& z, const Reduced<S>& zdot) {
  return DeformationRate<S>(data, ReferenceOf<S>(data), z, zdot);
}

}  // namespace shotdyn::part_interface
