#include "models/beam/beam_element.h"

#include <unsupported/Eigen/AutoDiff>

namespace shotdyn {
namespace {

constexpr int kN = kElementStateSize;
constexpr int kD = kElementDeformationSize;
using Grad = Eigen::Matrix<double, kN, 1>;
using Ad1 = Eigen::AutoDiffScalar<Grad>;                      // first derivatives
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1, kN, 1>>;  // and second
using Jacobian7 = Eigen::Matrix<double, kD, kN>;
using Matrix14 = Eigen::Matrix<double, kN, kN>;

LocalStiffness MakeLocalStiffness(const ElementStiffness& s) {
  LocalStiffness k = LocalStiffness::Zero();
  const double l = s.length_m;
  k(0, 0) = s.ea_n / l;
  // Torsion acts on θ_Bx − θ_Ax.
  const double kt = s.gj_n_m2 / l;
  k(1, 1) = kt;
  k(4, 4) = kt;
  k(1, 4) = -kt;
  k(4, 1) = -kt;
  // Bending about y (indices 2, 5) and about z (3, 6): Timoshenko natural stiffness.
  const double c = s.ei_n_m2 / (l * (1.0 + s.phi));
  const double diag = c * (4.0 + s.phi), off = c * (2.0 - s.phi);
  for (int axis : {2, 3}) {
    k(axis, axis) = diag;
    k(axis + 3, axis + 3) = diag;
    k(axis, axis + 3) = off;
    k(axis + 3, axis) = off;
  }
  return k;
}

/// ẏ_e = [v_A, v_B, ½ Ξ(q_A) ω_A, ½ Ξ(q_B) ω_B].
Grad StateRate(const ElementState& y, const ElementRates& rates) {
  Grad ydot;
  ydot.segment<6>(0) = rates.segment<6>(0);
  ydot.segment<4>(6) = 0.5 * QuatRateMatrix<double>(y.segment<4>(6)) * rates.segment<3>(6);
  ydot.segment<4>(10) = 0.5 * QuatRateMatrix<double>(y.segment<4>(10)) * rates.segment<3>(9);
  return ydot;
}

/// Loads from the generalised forces g = ∂U/∂y_e (+ damping): F = −g_p, M_L = −½ Ξ(q)ᵀ g_q.
void LoadsFromGeneralised(const ElementState& y, const Grad& g, ElementLoads& loads) {
  loads.segment<6>(0) = -g.segment<6>(0);
  loads.segment<3>(6) = -0.5 * QuatRateMatrix<double>(y.segment<4>(6)).transpose() * g.segment<4>(6);
  loads.segment<3>(9) = -0.5 * QuatRateMatrix<double>(y.segment<4>(10)).transpose() * g.segment<4>(10);
}

}  // namespace

BeamElementData MakeBeamElement(const ElementStiffness& stiffness, double stiffness_damping_s,
                                const Vec3<double>& p0_a, const Vec3<double>& p0_b, const Quat<double>& q0_a,
                                const Quat<double>& q0_b) {
  BeamElementData e;
  e.stiffness = stiffness;
  e.k_local = MakeLocalStiffness(stiffness);
  e.stiffness_damping_s = stiffness_damping_s;
  // Reference element frame: x on the reference chord, no twist relative to G.
  const Vec3<double> x_chord = (p0_b - p0_a).normalized();
  const Quat<double> q0_ge = QuatFromTwoUnitVectors<double>(Vec3<double>::UnitX(), x_chord);
  e.c_a = QuatMultiply<double>(QuatConjugate<double>(QuatNormalized<double>(q0_a)), q0_ge);
  e.c_b = QuatMultiply<double>(QuatConjugate<double>(QuatNormalized<double>(q0_b)), q0_ge);
  return e;
}

double ElementStrainEnergy(const BeamElementData& e, const ElementState& y) {
  const Eigen::Matrix<double, kD, 1> d = ElementDeformation<double>(e, y);
  return 0.5 * d.dot(e.k_local * d);
}

void ElementLoadsEval(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                      ElementLoads& loads) {
  Eigen::Matrix<Ad1, kN, 1> y_ad;
  for (int j = 0; j < kN; ++j) y_ad(j) = Ad1(y(j), kN, j);
  const Eigen::Matrix<Ad1, kD, 1> d_ad = ElementDeformation<Ad1>(e, y_ad);
  Eigen::Matrix<double, kD, 1> d;
  Jacobian7 b;
  for (int k = 0; k < kD; ++k) {
    d(k) = d_ad(k).value();
    b.row(k) = d_ad(k).derivatives().transpose();
  }
  Eigen::Matrix<double, kD, 1> s = e.k_local * d;
  if (e.stiffness_damping_s > 0.0) s += e.stiffness_damping_s * (e.k_local * (b * StateRate(y, rates)));
  LoadsFromGeneralised(y, b.transpose() * s, loads);
}

void ElementLoadsAndJacobian(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                             ElementLoads& loads, ElementLoadJacobian& d_state, ElementLoadRateJacobian& d_rates) {
  Eigen::Matrix<Ad2, kN, 1> y_ad;
  for (int j = 0; j < kN; ++j) {
    y_ad(j).value() = Ad1(y(j), kN, j);
    y_ad(j).derivatives().setConstant(Ad1(0.0));
    y_ad(j).derivatives()(j) = Ad1(1.0);
  }
  const Eigen::Matrix<Ad2, kD, 1> d_ad = ElementDeformation<Ad2>(e, y_ad);
  Eigen::Matrix<double, kD, 1> d;
  Jacobian7 b;
  std::array<Matrix14, kD> h;
  for (int k = 0; k < kD; ++k) {
    d(k) = d_ad(k).value().value();
    b.row(k) = d_ad(k).value().derivatives().transpose();
    for (int j = 0; j < kN; ++j) h[static_cast<size_t>(k)].row(j) = d_ad(k).derivatives()(j).derivatives().transpose();
  }

  const bool damped = e.stiffness_damping_s > 0.0;
  const Grad ydot = damped ? StateRate(y, rates) : Grad::Zero();
  const LocalStiffness c = e.stiffness_damping_s * e.k_local;
  Eigen::Matrix<double, kD, 1> s = e.k_local * d;
  if (damped) s += c * (b * ydot);
  const Grad g = b.transpose() * s;
  LoadsFromGeneralised(y, g, loads);

  // ∂g/∂y = Σ_k s_k H_k + Bᵀ K B (+ Bᵀ C ∂ḋ/∂y).
  Matrix14 dg = b.transpose() * e.k_local * b;
  for (int k = 0; k < kD; ++k) dg += s(k) * h[static_cast<size_t>(k)];
  Eigen::Matrix<double, kN, 12> dg_rates = Eigen::Matrix<double, kN, 12>::Zero();
  if (damped) {
    Jacobian7 dd;  // ∂ḋ/∂y_e
    for (int k = 0; k < kD; ++k) dd.row(k) = (h[static_cast<size_t>(k)] * ydot).transpose();
    dd.middleCols<4>(6) += b.middleCols<4>(6) * (0.5 * QuatRightPureMatrix<double>(rates.segment<3>(6)));
    dd.middleCols<4>(10) += b.middleCols<4>(10) * (0.5 * QuatRightPureMatrix<double>(rates.segment<3>(9)));
    dg += b.transpose() * c * dd;
    const Eigen::Matrix<double, kN, kD> btc = b.transpose() * c;
    dg_rates.middleCols<6>(0) = btc * b.middleCols<6>(0);
    dg_rates.middleCols<3>(6) = btc * b.middleCols<4>(6) * (0.5 * QuatRateMatrix<double>(y.segment<4>(6)));
    dg_rates.middleCols<3>(9) = btc * b.middleCols<4>(10) * (0.5 * QuatRateMatrix<double>(y.segment<4>(10)));
  }

  d_state.topRows<6>() = -dg.topRows<6>();
  for (int node = 0; node < 2; ++node) {
    const int qi = 6 + 4 * node;
    const Quat<double> q = y.segment<4>(qi);
    const Eigen::Matrix<double, 3, 4> xi_t = QuatRateMatrix<double>(q).transpose();
    d_state.middleRows<3>(6 + 3 * node) = -0.5 * xi_t * dg.middleRows<4>(qi);
    d_state.block<3, 4>(6 + 3 * node, qi) -= 0.5 * QuatRateMatrixTransposeJacobian<double>(g.segment<4>(qi));
    if (damped) d_rates.middleRows<3>(6 + 3 * node) = -0.5 * xi_t * dg_rates.middleRows<4>(qi);
  }
  if (damped) d_rates.topRows<6>() = -dg_rates.topRows<6>();
}

}  // namespace shotdyn
