#pragma once
// The two-node 3D Timoshenko beam element in a co-rotational frame.
//
// Element state  y_e = [p_GA_G (3), p_GB_G (3), q_GA (4), q_GB (4)]  (14 values):
// node positions in gun axes G and node quaternions (local principal axes L → G).
//
// Local deformations d = [u, θ_A (3), θ_B (3)] (7 values), all exactly invariant
// under rigid motion of the element (docs/theory.md §3):
//   u   = l − l0, the chord stretch;
//   θ_i = rotation of node i relative to the element frame E, in E's axes, where
//         E has its x-axis on the current chord and its twist set by the mean of
//         the two nodes' rotations (both measured from the stress-free, possibly
//         bowed, reference configuration).
// Strain energy  U = ½ dᵀ K_l d  with the 7×7 Timoshenko natural stiffness K_l:
//   axial EA/l0; torsion GJ/l0 on θ_Bx − θ_Ax; per bending plane
//   EI/(l0(1+Φ)) [[4+Φ, 2−Φ], [2−Φ, 4+Φ]] on the end rotations about that axis.
// Stiffness-proportional damping adds the generalised force Bᵀ β K_l ḋ.
//
// Because E follows the deformed chord, the internal force of every element is
// evaluated on the deformed geometry at every residual call: an axial force N
// turning with the chord produces the P-δ (buckling) moments the paper obtains by
// recalculating its stiffness coefficients (paper §2, after eq. 12).

#include <array>

#include <Eigen/Core>

#include "lib/math/rotation.h"
#include "models/beam/section.h"

namespace shotdyn {

inline constexpr int kElementStateSize = 14;   ///< [p_A, p_B, q_A, q_B]
inline constexpr int kElementDeformationSize = 7;

using ElementState = Eigen::Matrix<double, kElementStateSize, 1>;
using LocalStiffness = Eigen::Matrix<double, kElementDeformationSize, kElementDeformationSize>;

/// The local stiffness's pattern: `axial` at (0, 0); torsion on θ_Bx − θ_Ax, ±`torsion` on
/// (1, 4); bending about y (2, 5) and z (3, 6), `bend_diag` on each pair's diagonal and
/// `bend_off` between its two ends. The element's own (MakeBeamElement) and its derivatives
/// in ν and l0 (models/sensitivity/) share it.
[[nodiscard]] LocalStiffness LocalStiffnessOfEntries(double axial, double torsion, double bend_diag, double bend_off);

/// Immutable per-element data, computed once from the reference geometry.
struct BeamElementData {
  ElementStiffness stiffness;
  LocalStiffness k_local = LocalStiffness::Zero();
  double stiffness_damping_s = 0.0;  ///< β
  /// c_i = conj(q0_Gi) ⊗ q0_GE: maps node i's current rotation onto the element frame
  /// it would have if node i moved rigidly from the reference.
  Quat<double> c_a = Quat<double>(1, 0, 0, 0);
  Quat<double> c_b = Quat<double>(1, 0, 0, 0);
};

/// Builds the element data from the reference node positions and quaternions.
[[nodiscard]] BeamElementData MakeBeamElement(const ElementStiffness& stiffness, double stiffness_damping_s,
                                              const Vec3<double>& p0_a, const Vec3<double>& p0_b,
                                              const Quat<double>& q0_a, const Quat<double>& q0_b);

/// Local deformations d from the reduced element state z = [chord p_B − p_A (3), q_A (4), q_B (4)]:
/// d depends on the positions only through the chord, so AD runs over 11 inputs, not 14.
inline constexpr int kReducedStateSize = 11;

/// d from reduced state z and the element's reference data c_a, c_b, l0 given as scalars of
/// the same type (so that a derivative with respect to the reference geometry, a bow, can run
/// through it: models/sensitivity/bow_tangent.h).
template <class S>
Eigen::Matrix<S, kElementDeformationSize, 1> ElementDeformationReducedFrom(
    const Quat<S>& c_a, const Quat<S>& c_b, const S& length0_m, const Eigen::Matrix<S, kReducedStateSize, 1>& z) {
  const Vec3<S> chord = z.template segment<3>(0);
  const Quat<S> q_a = QuatNormalized<S>(z.template segment<4>(3));
  const Quat<S> q_b = QuatNormalized<S>(z.template segment<4>(7));
  const Quat<S> e_a = QuatMultiply<S>(q_a, c_a);
  Quat<S> e_b = QuatMultiply<S>(q_b, c_b);
  if (e_a.dot(e_b) < S(0)) e_b = -e_b;  // same hemisphere (q and −q are one rotation)
  const Quat<S> q_mean = QuatNormalized<S>(e_a + e_b);
  const Vec3<S> x_mean = QuatUnitXAxis<S>(q_mean);
  using std::sqrt;
  const S length = sqrt(chord.squaredNorm());
  const Vec3<S> x_chord = chord * (S(1) / length);
  const Quat<S> q_ge = QuatMultiply<S>(QuatFromTwoUnitVectors<S>(x_mean, x_chord), q_mean);
  const Quat<S> q_ge_conj = QuatConjugate<S>(q_ge);
  Eigen::Matrix<S, kElementDeformationSize, 1> d;
  d(0) = length - length0_m;
  d.template segment<3>(1) = QuatSmallAngleVector<S>(QuatMultiply<S>(q_ge_conj, e_a));
  d.template segment<3>(4) = QuatSmallAngleVector<S>(QuatMultiply<S>(q_ge_conj, e_b));
  return d;
}

template <class S>
Eigen::Matrix<S, kElementDeformationSize, 1> ElementDeformationReduced(
    const BeamElementData& e, const Eigen::Matrix<S, kReducedStateSize, 1>& z) {
  return ElementDeformationReducedFrom<S>(e.c_a.cast<S>(), e.c_b.cast<S>(), S(e.stiffness.length_m), z);
}

/// Local deformations d(y_e) (see header comment). Templated for AD.
template <class S>
Eigen::Matrix<S, kElementDeformationSize, 1> ElementDeformation(const BeamElementData& e,
                                                                 const Eigen::Matrix<S, kElementStateSize, 1>& y) {
  Eigen::Matrix<S, kReducedStateSize, 1> z;
  z.template segment<3>(0) = y.template segment<3>(3) - y.template segment<3>(0);
  z.template segment<8>(3) = y.template segment<8>(6);
  return ElementDeformationReduced<S>(e, z);
}

/// Element loads at the nodes: forces on A and B in G, moments on A and B in
/// each node's local axes L. Layout [F_A, F_B, M_A, M_B].
using ElementLoads = Eigen::Matrix<double, 12, 1>;
/// ∂(loads)/∂(y_e) and, with damping, ∂(loads)/∂(v_A, v_B, ω_A, ω_B).
using ElementLoadJacobian = Eigen::Matrix<double, 12, kElementStateSize>;
using ElementLoadRateJacobian = Eigen::Matrix<double, 12, 12>;

/// Node rates the damping term needs: [v_A, v_B, ω_A (L), ω_B (L)].
using ElementRates = Eigen::Matrix<double, 12, 1>;

/// Strain energy ½ dᵀ K d.
[[nodiscard]] double ElementStrainEnergy(const BeamElementData& e, const ElementState& y);

/// Loads only (residual path): first-order AD of d.
void ElementLoadsEval(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                      ElementLoads& loads);

/// Loads and their exact Jacobians (Jacobian path). Undamped elements use forward-mode AD
/// over the hand-written reverse sweep (beam_element_adjoint.h); damped ones second-order
/// (nested) forward AD of d. `d_rates` is only written with stiffness-proportional damping.
void ElementLoadsAndJacobian(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                             ElementLoads& loads, ElementLoadJacobian& d_state, ElementLoadRateJacobian& d_rates);

/// The derivative of an element's reference data with respect to a parameter p of the
/// stress-free geometry (a bow): dl0/dp, dK_l/dp, dc_a/dp, dc_b/dp.
struct BeamElementDataDerivative {
  double length_m = 0.0;
  LocalStiffness k_local = LocalStiffness::Zero();
  Quat<double> c_a = Quat<double>::Zero();
  Quat<double> c_b = Quat<double>::Zero();
};

/// ∂(loads)/∂p at a fixed state: the loads' derivative along `de` (forward-mode AD in p over
/// the nested AD of d(z) that gives B, through g = Bᵀ K_l (d + β B ż)), exact to rounding.
[[nodiscard]] ElementLoads ElementLoadsReferenceDerivative(const BeamElementData& e, const BeamElementDataDerivative& de,
                                                           const ElementState& y, const ElementRates& rates);

/// The nested-AD path for any element (reference implementation; used with damping).
void ElementLoadsAndJacobianNested(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                                   ElementLoads& loads, ElementLoadJacobian& d_state, ElementLoadRateJacobian& d_rates);

}  // namespace shotdyn
