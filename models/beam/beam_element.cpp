#include "models/beam/beam_element.h"

#include <unsupported/Eigen/AutoDiff>

#include "models/beam/beam_element_adjoint.h"

namespace shotdyn {
namespace {

constexpr int kN = kElementStateSize;
constexpr int kZ = kReducedStateSize;
constexpr int kD = kElementDeformationSize;
using Grad = Eigen::Matrix<double, kN, 1>;
using ZGrad = Eigen::Matrix<double, kZ, 1>;
using Ad1 = Eigen::AutoDiffScalar<ZGrad>;                      // first derivatives in z
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1, kZ, 1>>;  // and second
using Jacobian7 = Eigen::Matrix<double, kD, kN>;
using Matrix14 = Eigen::Matrix<double, kN, kN>;
using MatrixZ = Eigen::Matrix<double, kZ, kZ>;

/// z = T y with z = [p_B − p_A, q_A, q_B]: T is the constant 11×14 selection
/// [[−I₃, I₃, 0], [0, 0, I₈]], so B_y = B_z T and H_y = Tᵀ H_z T.
ZGrad Reduce(const ElementState& y) {
  ZGrad z;
  z.segment<3>(0) = y.segment<3>(3) - y.segment<3>(0);
  z.segment<8>(3) = y.segment<8>(6);
  return z;
}

Eigen::Matrix<double, 1, kN> ExpandRow(const Eigen::Matrix<double, 1, kZ>& bz) {
  Eigen::Matrix<double, 1, kN> b;
  b.segment<3>(0) = -bz.segment<3>(0);
  b.segment<3>(3) = bz.segment<3>(0);
  b.segment<8>(6) = bz.segment<8>(3);
  return b;
}

/// g_y = Tᵀ g_z.
Grad ExpandGradient(const ZGrad& gz) { return ExpandRow(gz.transpose()).transpose(); }

/// Tᵀ M T for a general (not necessarily symmetric) 11×11 M.
Matrix14 ExpandMatrix(const MatrixZ& mz) {
  Eigen::Matrix<double, kZ, kN> mt;
  for (int i = 0; i < kZ; ++i) mt.row(i) = ExpandRow(mz.row(i));
  Matrix14 out;
  for (int j = 0; j < kN; ++j) out.col(j) = ExpandRow(mt.col(j).transpose()).transpose();
  return out;
}

Matrix14 ExpandHessian(const MatrixZ& hz) {
  Matrix14 h;
  const auto cc = hz.topLeftCorner<3, 3>();
  const auto cq = hz.topRightCorner<3, 8>();
  const auto qq = hz.bottomRightCorner<8, 8>();
  h.block<3, 3>(0, 0) = cc;
  h.block<3, 3>(0, 3) = -cc;
  h.block<3, 3>(3, 0) = -cc;
  h.block<3, 3>(3, 3) = cc;
  h.block<3, 8>(0, 6) = -cq;
  h.block<3, 8>(3, 6) = cq;
  h.block<8, 3>(6, 0) = -cq.transpose();
  h.block<8, 3>(6, 3) = cq.transpose();
  h.block<8, 8>(6, 6) = qq;
  return h;
}

LocalStiffness MakeLocalStiffness(const ElementStiffness& s) {
  const double l = s.length_m;
  // Bending: the Timoshenko natural stiffness.
  const double c = s.ei_n_m2 / (l * (1.0 + s.phi));
  return LocalStiffnessOfEntries(s.ea_n / l, s.gj_n_m2 / l, c * (4.0 + s.phi), c * (2.0 - s.phi));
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

LocalStiffness LocalStiffnessOfEntries(double axial, double torsion, double bend_diag, double bend_off) {
  LocalStiffness k = LocalStiffness::Zero();
  k(0, 0) = axial;
  k(1, 1) = torsion;
  k(4, 4) = torsion;
  k(1, 4) = -torsion;
  k(4, 1) = -torsion;
  for (int axis : {2, 3}) {
    k(axis, axis) = bend_diag;
    k(axis + 3, axis + 3) = bend_diag;
    k(axis, axis + 3) = bend_off;
    k(axis + 3, axis) = bend_off;
  }
  return k;
}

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

namespace {

/// Load Jacobian from the generalised force g and its derivative dg = ∂g/∂y:
/// F = −g_p, M = −½ Ξ(q)ᵀ g_q, so ∂M/∂y = −½ Ξ(q)ᵀ ∂g_q/∂y − ½ ∂(Ξᵀ g_q)/∂q.
void LoadJacobianFromGeneralised(const ElementState& y, const Grad& g, const Matrix14& dg,
                                 ElementLoadJacobian& d_state) {
  d_state.topRows<6>() = -dg.topRows<6>();
  for (int node = 0; node < 2; ++node) {
    const int qi = 6 + 4 * node;
    const Eigen::Matrix<double, 3, 4> xi_t = QuatRateMatrix<double>(Quat<double>(y.segment<4>(qi))).transpose();
    d_state.middleRows<3>(6 + 3 * node) = -0.5 * xi_t * dg.middleRows<4>(qi);
    d_state.block<3, 4>(6 + 3 * node, qi) -= 0.5 * QuatRateMatrixTransposeJacobian<double>(g.segment<4>(qi));
  }
}

}  // namespace

void ElementLoadsEval(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                      ElementLoads& loads) {
  const ZGrad z = Reduce(y);
  if (e.stiffness_damping_s == 0.0) {  // reverse sweep: g = ∂U/∂z directly
    LoadsFromGeneralised(y, ExpandGradient(adjoint::GeneralisedElasticForce<double>(e, z, nullptr)), loads);
    return;
  }
  // Damped: the deformation rate ḋ = B ż is one directional derivative of d(z) along the
  // reduced rate ż (a dual number, not the full 11-column B), then the reverse sweep carries
  // the stress K d + β K ḋ back to the generalised forces: g = Bᵀ K (d + β ḋ).
  const Grad ydot = StateRate(y, rates);
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  Eigen::Matrix<Dual, kZ, 1> z_dual;
  for (int j = 0; j < kZ; ++j) {
    const double zdot = j < 3 ? ydot(3 + j) - ydot(j) : ydot(3 + j);  // chord rate v_B − v_A, then q̇_A, q̇_B
    z_dual(j) = Dual(z(j), Eigen::Matrix<double, 1, 1>(zdot));
  }
  const Eigen::Matrix<Dual, kD, 1> d_dual = ElementDeformationReduced<Dual>(e, z_dual);
  Eigen::Matrix<double, kD, 1> d_rate;
  for (int k = 0; k < kD; ++k) d_rate(k) = d_dual(k).derivatives()(0);
  const Eigen::Matrix<double, kD, 1> s_damp = e.stiffness_damping_s * (e.k_local * d_rate);
  LoadsFromGeneralised(y, ExpandGradient(adjoint::GeneralisedElasticForce<double>(e, z, nullptr, &s_damp)), loads);
}

static void ElementLoadsAndJacobianForwardOverReverse(const BeamElementData& e, const ElementState& y, ElementLoads& loads,
                                               ElementLoadJacobian& d_state) {
  const ZGrad z = Reduce(y);
  Eigen::Matrix<Ad1, kZ, 1> z_ad;
  for (int j = 0; j < kZ; ++j) z_ad(j) = Ad1(z(j), kZ, j);
  const Eigen::Matrix<Ad1, kZ, 1> g_ad = adjoint::GeneralisedElasticForce<Ad1>(e, z_ad, nullptr);
  ZGrad gz;
  MatrixZ dgz;
  for (int i = 0; i < kZ; ++i) {
    gz(i) = g_ad(i).value();
    dgz.row(i) = g_ad(i).derivatives().transpose();
  }
  const Grad g = ExpandGradient(gz);
  LoadsFromGeneralised(y, g, loads);
  LoadJacobianFromGeneralised(y, g, ExpandMatrix(dgz), d_state);
}

void ElementLoadsAndJacobian(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                             ElementLoads& loads, ElementLoadJacobian& d_state, ElementLoadRateJacobian& d_rates) {
  if (e.stiffness_damping_s == 0.0) {
    ElementLoadsAndJacobianForwardOverReverse(e, y, loads, d_state);
    return;
  }
  ElementLoadsAndJacobianNested(e, y, rates, loads, d_state, d_rates);
}

void ElementLoadsAndJacobianNested(const BeamElementData& e, const ElementState& y, const ElementRates& rates,
                                   ElementLoads& loads, ElementLoadJacobian& d_state, ElementLoadRateJacobian& d_rates) {
  const ZGrad z = Reduce(y);
  Eigen::Matrix<Ad2, kZ, 1> z_ad;
  for (int j = 0; j < kZ; ++j) {
    z_ad(j).value() = Ad1(z(j), kZ, j);
    z_ad(j).derivatives().setConstant(Ad1(0.0));
    z_ad(j).derivatives()(j) = Ad1(1.0);
  }
  const Eigen::Matrix<Ad2, kD, 1> d_ad = ElementDeformationReduced<Ad2>(e, z_ad);
  Eigen::Matrix<double, kD, 1> d;
  Jacobian7 b;
  std::array<Matrix14, kD> h;
  for (int k = 0; k < kD; ++k) {
    d(k) = d_ad(k).value().value();
    b.row(k) = ExpandRow(d_ad(k).value().derivatives().transpose());
    MatrixZ hz;
    for (int j = 0; j < kZ; ++j) hz.row(j) = d_ad(k).derivatives()(j).derivatives().transpose();
    h[static_cast<size_t>(k)] = ExpandHessian(hz);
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

  LoadJacobianFromGeneralised(y, g, dg, d_state);
  if (damped) {
    d_rates.topRows<6>() = -dg_rates.topRows<6>();
    for (int node = 0; node < 2; ++node) {
      const int qi = 6 + 4 * node;
      const Eigen::Matrix<double, 3, 4> xi_t = QuatRateMatrix<double>(Quat<double>(y.segment<4>(qi))).transpose();
      d_rates.middleRows<3>(6 + 3 * node) = -0.5 * xi_t * dg_rates.middleRows<4>(qi);
    }
  }
}

ElementLoads ElementLoadsReferenceDerivative(const BeamElementData& e, const BeamElementDataDerivative& de,
                                             const ElementState& y, const ElementRates& rates) {
  // P: a value and its derivative in p; Z: a P and its 11 derivatives in z (B, with dB/dp).
  using P = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  using Z = Eigen::AutoDiffScalar<Eigen::Matrix<P, kZ, 1>>;
  const auto in_p = [](double v, double dv) { return P(v, Eigen::Matrix<double, 1, 1>(dv)); };
  const auto constant_z = [&](double v, double dv) {
    Z out;
    out.value() = in_p(v, dv);
    out.derivatives().setConstant(in_p(0.0, 0.0));
    return out;
  };
  const ZGrad z = Reduce(y);
  Eigen::Matrix<Z, kZ, 1> z_ad;
  for (int j = 0; j < kZ; ++j) {
    z_ad(j) = constant_z(z(j), 0.0);
    z_ad(j).derivatives()(j) = in_p(1.0, 0.0);
  }
  Quat<Z> c_a, c_b;
  for (int k = 0; k < 4; ++k) {
    c_a(k) = constant_z(e.c_a(k), de.c_a(k));
    c_b(k) = constant_z(e.c_b(k), de.c_b(k));
  }
  const Eigen::Matrix<Z, kD, 1> d_ad =
      ElementDeformationReducedFrom<Z>(c_a, c_b, constant_z(e.stiffness.length_m, de.length_m), z_ad);
  // ż, the reduced state rate (the damped path of ElementLoadsEval).
  const Grad ydot = StateRate(y, rates);
  Eigen::Matrix<double, kZ, 1> zdot;
  for (int j = 0; j < kZ; ++j) zdot(j) = j < 3 ? ydot(3 + j) - ydot(j) : ydot(3 + j);
  Eigen::Matrix<P, kD, 1> strain;  // d + β B ż
  Eigen::Matrix<P, kD, kZ> b;
  for (int k = 0; k < kD; ++k) {
    strain(k) = d_ad(k).value();
    P rate = in_p(0.0, 0.0);
    for (int j = 0; j < kZ; ++j) {
      b(k, j) = d_ad(k).derivatives()(j);
      rate += b(k, j) * zdot(j);
    }
    strain(k) += e.stiffness_damping_s * rate;
  }
  Eigen::Matrix<P, kD, 1> stress;  // K_l (d + β B ż), K_l with its derivative
  for (int i = 0; i < kD; ++i) {
    stress(i) = in_p(0.0, 0.0);
    for (int k = 0; k < kD; ++k) stress(i) += in_p(e.k_local(i, k), de.k_local(i, k)) * strain(k);
  }
  ZGrad dg;  // d/dp of g_z = Bᵀ K_l (d + β B ż)
  for (int j = 0; j < kZ; ++j) {
    P g = in_p(0.0, 0.0);
    for (int k = 0; k < kD; ++k) g += b(k, j) * stress(k);
    dg(j) = g.derivatives().size() == 0 ? 0.0 : g.derivatives()(0);
  }
  // The loads are linear in g at a fixed state: their derivative is the loads of dg.
  ElementLoads loads;
  LoadsFromGeneralised(y, ExpandGradient(dg), loads);
  return loads;
}

}  // namespace shotdyn
