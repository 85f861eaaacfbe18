#include "models/loads/part_interface.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "models/loads/part_interface_adjoint.h"
#include "models/loads/part_interface_deformation.h"
#include "models/loads/smooth.h"
#include "models/shot/shot_mesh.h"

namespace shotdyn {

using part_interface::OuterFrame;
using part_interface::OuterPoint;
using part_interface::Value;

template <class S>
void PartInterfaceLink::Compute(double /*t*/, const std::array<NodeKinematics<S>, 3>& x,
                                std::array<NodeWrench<S>, 3>& out) const {
  ComputeAt<S>(x, part_interface::ReferenceOf<S>(data_), out);
}

template <class S>
void PartInterfaceLink::ComputeAt(const std::array<NodeKinematics<S>, 3>& x, const part_interface::LinkReference<S>& ref,
                                  std::array<NodeWrench<S>, 3>& out) const {
  // δ by the forward sweep of the adjoint's tape; g = Bᵀ s by its backward sweep below, never
  // the 18 columns of B (which, nested inside the Jacobian's AD, cost ~19× a value evaluation).
  const part_interface::Reduced<S> z = part_interface::ReducedState<S>(x);
  const adjoint::LinkDeformationTape<S> tape(data_, ref, z);
  const part_interface::Deformations<S>& del = tape.Deformation();

  // Deformation rates δ̇ = B ż: one directional derivative along ż.
  const double tau = data_.damping_time_s;
  part_interface::Deformations<S> rate = part_interface::Deformations<S>::Zero();
  if (tau > 0.0) rate = part_interface::DeformationRate<S>(data_, ref, z, part_interface::ReducedRate<S>(x));

  // s = ∂U/∂δ + τ (∂²U/∂δ²) δ̇: Kelvin–Voigt, F = F_s + τ dF_s/dt.
  const double l = data_.length_m;
  const double ka = data_.axial_stiffness * l, kt = data_.torsional_stiffness * l, kr = data_.radial_stiffness * l;
  const double n = data_.exponent;
  Eigen::Matrix<S, 4, 1> s;
  s(0) = (del(0) + rate(0) * S(tau)) * S(ka);
  s(3) = (del(3) + rate(3) * S(tau)) * S(kt);
  if (n == 1.0) {
    s(1) = (del(1) + rate(1) * S(tau)) * S(kr);
    s(2) = (del(2) + rate(2) * S(tau)) * S(kr);
  } else {
    // F⊥ = k_r l |Δ⊥|ⁿ⁻¹ Δ⊥, tangent stiffness k_r l |Δ⊥|ⁿ⁻¹ (𝟙 + (n − 1) ê êᵀ).
    const S r2 = del(1) * del(1) + del(2) * del(2);
    const S g = PositivePower(r2, 0.5 * (n - 1.0)) * S(kr);  // k_r l |Δ⊥|ⁿ⁻¹ (0 at Δ⊥ = 0)
    s(1) = g * (del(1) + rate(1) * S(tau));
    s(2) = g * (del(2) + rate(2) * S(tau));
    if (tau > 0.0 && Value(r2) > 0.0) {
      const S c = g * S(tau * (n - 1.0)) * (del(1) * rate(1) + del(2) * rate(2)) / r2;
      s(1) += c * del(1);
      s(2) += c * del(2);
    }
  }

  // Generalised forces g = Bᵀ s; loads −∂U/∂p on the positions, −½ Ξ(q)ᵀ ∂U/∂q on the rotations.
  const part_interface::Reduced<S> gz = tape.GeneralisedForce(s);
  const Vec3<S> g_ia = gz.template segment<3>(0), g_c = gz.template segment<3>(3);
  out[0].f_G = -g_ia;
  out[1].f_G = g_ia + g_c;
  out[2].f_G = -g_c;
  for (size_t k = 0; k < 3; ++k)
    out[k].m_L = QuatRateMatrix<S>(x[k].q_GL).transpose() * Quat<S>(gz.template segment<4>(6 + 4 * static_cast<int>(k))) * S(-0.5);
}

template void PartInterfaceLink::Compute<double>(double, const std::array<NodeKinematics<double>, 3>&,
                                                 std::array<NodeWrench<double>, 3>&) const;
template void PartInterfaceLink::Compute<PartInterfaceLink::Ad>(double, const std::array<NodeKinematics<Ad>, 3>&,
                                                                std::array<NodeWrench<Ad>, 3>&) const;

void PartInterfaceLink::ReferenceDerivative(std::span<const NodeKinematics<double>> x, const Vec3<double>& dd0_L,
                                            const Quat<double>& dc_i, std::array<NodeWrench<double>, 3>& out) const {
  // One forward-mode direction: the state held (derivative 0), the reference data moving.
  using P = ReferenceDual;
  auto in_p = [](double v, double dv) { return P(v, Eigen::Matrix<double, 1, 1>(dv)); };
  std::array<NodeKinematics<P>, 3> xp;
  for (size_t n = 0; n < 3; ++n) {
    for (int k = 0; k < 3; ++k) {
      xp[n].p_GN_G(k) = in_p(x[n].p_GN_G(k), 0.0);
      xp[n].v_GN_G(k) = in_p(x[n].v_GN_G(k), 0.0);
      xp[n].w_GN_L(k) = in_p(x[n].w_GN_L(k), 0.0);
    }
    for (int k = 0; k < 4; ++k) xp[n].q_GL(k) = in_p(x[n].q_GL(k), 0.0);
  }
  part_interface::LinkReference<P> ref;
  for (int k = 0; k < 3; ++k) ref.d0_L(k) = in_p(data_.d0_L(k), dd0_L(k));
  for (int k = 0; k < 4; ++k) ref.c_i(k) = in_p(data_.c_i(k), dc_i(k));
  std::array<NodeWrench<P>, 3> w;
  ComputeAt<P>(xp, ref, w);
  auto d = [](const P& v) { return v.derivatives().size() == 0 ? 0.0 : v.derivatives()(0); };
  for (size_t n = 0; n < 3; ++n)
    for (int k = 0; k < 3; ++k) {
      out[n].f_G(k) = d(w[n].f_G(k));
      out[n].m_L(k) = d(w[n].m_L(k));
    }
}

Eigen::Vector4d PartInterfaceLink::Deformation(std::span<const NodeKinematics<double>> x) const {
  return part_interface::LinkDeformation<double>(data_, x[0].p_GN_G - x[1].p_GN_G, x[2].p_GN_G - x[1].p_GN_G, x[0].q_GL,
                                                 x[1].q_GL, x[2].q_GL);
}

double PartInterfaceLink::PotentialEnergy(std::span<const NodeKinematics<double>> x) const {
  const Eigen::Vector4d d = Deformation(x);
  const double l = data_.length_m, n = data_.exponent;
  const double r = std::hypot(d(1), d(2));
  return data_.radial_stiffness * l * std::pow(r, n + 1.0) / (n + 1.0) + 0.5 * data_.axial_stiffness * l * d(0) * d(0) +
         0.5 * data_.torsional_stiffness * l * d(3) * d(3);
}

std::string PartInterfaceLink::ChannelName(int i) const {
  return data_.name + (i == 0 ? " radial_m" : " twist_rad");
}

void PartInterfaceLink::Channels(double /*t*/, std::span<const NodeKinematics<double>> x, std::span<double> out) const {
  const Eigen::Vector4d d = Deformation(x);
  out[0] = std::hypot(d(1), d(2));
  out[1] = d(3);
}

std::vector<std::unique_ptr<PartInterfaceLink>> BuildPartInterface(const InterfaceSpec& spec, size_t index, const ShotMesh& model) {
  const std::string key = "key 'interface[" + std::to_string(index) + "]";
  // The parts exist, differ and are flexible: BuildLoads checks it first (case_checks::InterfaceParts).
  const int outer = model.PartIndex(spec.outer), inner = model.PartIndex(spec.inner);
  assert(outer != inner && model.Parts()[static_cast<size_t>(outer)].NodeCount() >= 2 &&
         model.Parts()[static_cast<size_t>(inner)].NodeCount() >= 2);
  const PartMesh& om = model.Parts()[static_cast<size_t>(outer)];
  const PartMesh& im = model.Parts()[static_cast<size_t>(inner)];
  auto x0 = [](const PartMesh& m, int i) { return m.nodes[static_cast<size_t>(i)].p0_GN_G(0); };
  const double o_lo = x0(om, 0), o_hi = x0(om, om.NodeCount() - 1);
  const double i_lo = x0(im, 0), i_hi = x0(im, im.NodeCount() - 1);
  // Range: as given, or (to ≤ from, i.e. not set) the parts' overlap; never beyond the inner part.
  double from = spec.from_x_m, to = spec.to_x_m;
  if (!(to > from)) {
    from = std::max(o_lo, i_lo);
    to = std::min(o_hi, i_hi);
  }
  from = std::max(from, i_lo);
  to = std::min(to, i_hi);
  const double tol = 1e-9 * std::max({1.0, std::abs(o_lo), std::abs(o_hi), std::abs(i_lo), std::abs(i_hi)});
  std::vector<int> in_range;
  for (int j = 0; j < im.NodeCount(); ++j)
    if (x0(im, j) >= from - tol && x0(im, j) <= to + tol) in_range.push_back(j);
  if (!(to > from) || in_range.empty())
    throw std::invalid_argument(key + "': no node of part '" + spec.inner + "' lies in [from_x, to_x] = [" +
                                std::to_string(spec.from_x_m) + ", " + std::to_string(spec.to_x_m) + "] m within the parts' overlap");

  std::vector<std::unique_ptr<PartInterfaceLink>> links;
  for (size_t k = 0; k < in_range.size(); ++k) {
    const int j = in_range[k];
    const double xj = x0(im, j);
    if (xj < o_lo - tol || xj > o_hi + tol)
      throw std::invalid_argument(key + "': node " + std::to_string(j) + " of part '" + spec.inner + "' at x = " + std::to_string(xj) +
                                  " m lies outside part '" + spec.outer + "' (x from " + std::to_string(o_lo) + " to " +
                                  std::to_string(o_hi) + " m)");
    // Tributary length: half-way to each in-range neighbour; the first and last take the
    // range to its ends, so Σ l = to − from.
    const double lo = k == 0 ? from : 0.5 * (x0(im, in_range[k - 1]) + xj);
    const double hi = k + 1 == in_range.size() ? to : 0.5 * (xj + x0(im, in_range[k + 1]));
    int e = 0;
    while (e + 1 < om.ElementCount() && xj > x0(om, e + 1)) ++e;
    const MeshNode& a = om.nodes[static_cast<size_t>(e)];
    const MeshNode& bn = om.nodes[static_cast<size_t>(e) + 1];
    const MeshNode& ni = im.nodes[static_cast<size_t>(j)];
    InterfaceLinkData d;
    d.xi = std::clamp((xj - a.p0_GN_G(0)) / (bn.p0_GN_G(0) - a.p0_GN_G(0)), 0.0, 1.0);
    const Quat<double> qa0 = QuatNormalized<double>(a.q0_GL), qb0 = QuatNormalized<double>(bn.q0_GL);
    const Quat<double> q0_o = OuterFrame<double>(d.xi, qa0, qb0);
    const Vec3<double> r0_o = OuterPoint<double>(d.xi, bn.p0_GN_G - a.p0_GN_G, qa0, qb0);
    d.d0_L = QuatToMatrix<double>(q0_o).transpose() * (ni.p0_GN_G - a.p0_GN_G - r0_o);
    d.c_i = QuatMultiply<double>(QuatConjugate<double>(ni.q0_GL), q0_o);
    d.nodes = {model.GlobalNode(inner, j), model.GlobalNode(outer, e), model.GlobalNode(outer, e + 1)};
    d.length_m = std::max(0.0, hi - lo);
    d.radial_stiffness = spec.radial_stiffness;
    d.exponent = spec.exponent;
    d.axial_stiffness = spec.axial_stiffness;
    d.torsional_stiffness = spec.torsional_stiffness;
    d.damping_time_s = spec.damping_time_s;
    d.name = "interface[" + std::to_string(index) + "] " + model.NodeLabel(d.nodes[0]) + " to " + spec.outer + ".element[" +
             std::to_string(e) + "]";
    links.push_back(std::make_unique<PartInterfaceLink>(std::move(d)));
  }
  return links;
}

}  // namespace shotdyn
