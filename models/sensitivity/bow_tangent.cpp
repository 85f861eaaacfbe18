#include "models/sensitivity/bow_tangent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/AutoDiff>

#include "models/contact/band_contact.h"
#include "models/contact/bore.h"
#include "models/loads/material_point.h"
#include "models/loads/part_interface.h"
#include "models/loads/part_interface_deformation.h"
#include "models/sensitivity/started_tangent_system.h"
#include "models/shot/pin.h"
#include "models/shot/shot_mesh.h"
#include "models/shot/shot_model_builder.h"
#include "models/shot/state_access.h"

namespace shotdyn {
namespace {

namespace off = node_offset;
using P = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;  // a value and its derivative in p

P InP(double v, double dv) { return P(v, Eigen::Matrix<double, 1, 1>(dv)); }
double Value(const P& v) { return v.value(); }
double Derivative(const P& v) { return v.derivatives().size() == 0 ? 0.0 : v.derivatives()(0); }

Vec3<P> UnitXP() { return Vec3<P>(InP(1.0, 0.0), InP(0.0, 0.0), InP(0.0, 0.0)); }

Vec3<P> Normalised(const Vec3<P>& v) {
  using std::sqrt;
  const P inv = P(1.0) / sqrt(v.squaredNorm());
  return v * inv;
}

/// The reference values the AD recomputes must be the mesh's own (the same formulas): a
/// change of BuildPartMesh or MakeBeamElement that this file does not follow shows here.
void RequireSame(double ad, double mesh, const char* what) {
  if (std::abs(ad - mesh) > 1e-12 * std::max(1.0, std::abs(mesh)))
    throw std::logic_error(std::string("bow derivative: the recomputed reference ") + what +
                           " differs from the mesh's (BuildPartMesh / MakeBeamElement changed?)");
}

bool BowsDiffer(const BowSpec& a, const BowSpec& b) {
  return a.shape != b.shape || a.amplitude_y_m != b.amplitude_y_m || a.amplitude_z_m != b.amplitude_z_m ||
         a.table_x_m != b.table_x_m || a.table_y_m != b.table_y_m || a.table_z_m != b.table_z_m;
}

}  // namespace

std::string BowPartMoved(const CaseSpec& base, const CaseSpec& moved) {
  for (size_t i = 0; i < base.parts.size() && i < moved.parts.size(); ++i)
    if (BowsDiffer(base.parts[i].bow, moved.parts[i].bow)) return base.parts[i].name;
  return {};
}

LocalStiffness LocalStiffnessLengthDerivative(const ElementStiffness& s) {
  const double l = s.length_m, l2 = l * l, phi = s.phi, q = 1.0 + phi;
  // d/dl of (EI/l) h(Φ), h = (4+Φ)/(1+Φ) or (2−Φ)/(1+Φ), h' = −3/(1+Φ)², dΦ/dl = −2Φ/l.
  const double shear = 6.0 * phi / (q * q);
  const double diag = s.ei_n_m2 / l2 * (shear - (4.0 + phi) / q);
  const double offd = s.ei_n_m2 / l2 * (shear - (2.0 - phi) / q);
  return LocalStiffnessOfEntries(-s.ea_n / l2, -s.gj_n_m2 / l2, diag, offd);
}

BowDerivative::BowDerivative(const ShotModel& base, const CaseSpec& base_spec, const CaseSpec& at_step,
                             const CaseSpec& at_twice, double step)
    : base_(base) {
  const std::string name = BowPartMoved(base_spec, at_step);
  if (name.empty()) throw std::invalid_argument("it does not move any part's bow");
  if (base.FusedRigid()) throw std::invalid_argument("the shot is one rigid body (run.shot_model = \"rigid\"): its CG and inertias move with the bow nonlinearly");
  if (base.Barrel() != nullptr) throw std::invalid_argument("a bow is not differentiated with a [barrel]");
  const int part = base.PartIndex(name);
  const PartMesh& pm = base.Parts()[static_cast<size_t>(part)];
  if (pm.rigid)
    throw std::invalid_argument("part '" + name + "' is rigid: its CG and inertias move with the bow nonlinearly");

  // δp0: the secant of the node places, which must be affine in the key (a half-sine's or a
  // table's offsets are; a table's stations are not) and move nothing but y, z.
  const ShotMesh one(at_step), two(at_twice);
  const PartMesh& m1 = one.Parts()[static_cast<size_t>(part)];
  const PartMesh& m2 = two.Parts()[static_cast<size_t>(part)];
  if (m1.NodeCount() != pm.NodeCount() || m2.NodeCount() != pm.NodeCount())
    throw std::invalid_argument("it changes part '" + name + "''s mesh");
  const int n_nodes = pm.NodeCount();
  std::vector<Vec3<double>> dp(static_cast<size_t>(n_nodes));
  const double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < n_nodes; ++i) {
    const MeshNode &n0 = pm.nodes[static_cast<size_t>(i)], &n1 = m1.nodes[static_cast<size_t>(i)],
                   &n2 = m2.nodes[static_cast<size_t>(i)];
    if (n0.station_m != n1.station_m || n0.station_m != n2.station_m || n0.mass_kg != n1.mass_kg ||
        n0.p0_GN_G(0) != n1.p0_GN_G(0) || n0.p0_GN_G(0) != n2.p0_GN_G(0))
      throw std::invalid_argument("it moves part '" + name + "''s stations or masses, not only its bow offsets");
    const Vec3<double> first = n1.p0_GN_G - n0.p0_GN_G, second = n2.p0_GN_G - 2.0 * n1.p0_GN_G + n0.p0_GN_G;
    const double size = std::max({n0.p0_GN_G.norm(), n1.p0_GN_G.norm(), n2.p0_GN_G.norm()});
    if (second.norm() > 64.0 * eps * size + 1e-9 * first.norm())
      throw std::invalid_argument("the nodes' reference places are not affine in it (a table's stations?)");
    dp[static_cast<size_t>(i)] = first / step;
  }

  // δq0 and the elements' δl0, δc: forward AD in p through the mesh's formulas.
  std::vector<Vec3<P>> p0(static_cast<size_t>(n_nodes));
  for (int i = 0; i < n_nodes; ++i)
    for (int k = 0; k < 3; ++k)
      p0[static_cast<size_t>(i)](k) = InP(pm.nodes[static_cast<size_t>(i)].p0_GN_G(k), dp[static_cast<size_t>(i)](k));
  std::vector<Quat<P>> q0(static_cast<size_t>(n_nodes));
  for (int i = 0; i < n_nodes; ++i) {
    const size_t ui = static_cast<size_t>(i);
    const size_t a = i == 0 ? 0 : ui - 1, b = i + 1 == n_nodes ? ui : ui + 1;
    q0[ui] = QuatFromTwoUnitVectors<P>(UnitXP(), Normalised(p0[b] - p0[a]));
    for (int k = 0; k < 4; ++k) RequireSame(Value(q0[ui](k)), pm.nodes[ui].q0_GL(k), "orientation");
  }
  const int g0 = base.GlobalNode(part, 0);
  for (int e = 0; e < pm.ElementCount(); ++e) {
    const size_t ue = static_cast<size_t>(e);
    Element el;
    el.a = g0 + e;
    el.b = g0 + e + 1;
    el.data = pm.elements[ue];
    const Vec3<P> chord = p0[ue + 1] - p0[ue];
    using std::sqrt;
    const P length = sqrt(chord.squaredNorm());
    const Quat<P> q0_ge = QuatFromTwoUnitVectors<P>(UnitXP(), Normalised(chord));
    const Quat<P> c_a = QuatMultiply<P>(QuatConjugate<P>(QuatNormalized<P>(q0[ue])), q0_ge);
    const Quat<P> c_b = QuatMultiply<P>(QuatConjugate<P>(QuatNormalized<P>(q0[ue + 1])), q0_ge);
    RequireSame(Value(length), el.data.stiffness.length_m, "element length");
    el.derivative.length_m = Derivative(length);
    el.derivative.k_local = LocalStiffnessLengthDerivative(el.data.stiffness) * el.derivative.length_m;
    for (int k = 0; k < 4; ++k) {
      RequireSame(Value(c_a(k)), el.data.c_a(k), "element frame");
      RequireSame(Value(c_b(k)), el.data.c_b(k), "element frame");
      el.derivative.c_a(k) = Derivative(c_a(k));
      el.derivative.c_b(k) = Derivative(c_b(k));
    }
    elements_.push_back(el);
  }

  // The pins: their residual is affine in the target (a node's reference place); a default
  // penalty stiffness (from the adjacent elements' length) is not.
  const ShotModelContents c0 = BuildShotModel(base_spec), c1 = BuildShotModel(at_step);
  if (c0.views.pins.size() != c1.views.pins.size()) throw std::logic_error("bow derivative: the pins differ");
  for (size_t i = 0; i < c0.views.pins.size(); ++i) {
    const PinData &d0 = c0.views.pins[i]->Data(), &d1 = c1.views.pins[i]->Data();
    if (d0.node != d1.node || d0.components != d1.components || d0.constraint != d1.constraint || d0.mu0 != d1.mu0)
      throw std::logic_error("bow derivative: the pins differ");
    if (d0.stiffness_n_m != d1.stiffness_n_m || d0.damping_n_s_m != d1.damping_n_s_m)
      throw std::invalid_argument(d0.name + ": its default penalty stiffness follows the bowed elements' length (give "
                                            "the pin a stiffness)");
    for (size_t j = 0; j < d0.components.size(); ++j) {
      const int k = d0.components[j];
      const double dt = (d1.target(k) - d0.target(k)) / step;
      if (dt == 0.0) continue;
      // constraint: r_μ = p_k − t_k; penalty: r_v = K (p_k − t_k) + C v_k.
      if (d0.constraint) pin_rows_.push_back({static_cast<size_t>(d0.mu0) + j, -dt});
      else pin_rows_.push_back({static_cast<size_t>(StateRow(d0.node, off::kVelocity, k)), -d0.stiffness_n_m * dt});
    }
  }

  // Every node's reference place and axes in P (derivative 0 off the part).
  auto p0_of = [&](int g) {
    const int local = g - g0;
    if (local >= 0 && local < n_nodes) return p0[static_cast<size_t>(local)];
    const Vec3<double>& v = base.Node(g).p0_GN_G;
    return Vec3<P>(InP(v(0), 0.0), InP(v(1), 0.0), InP(v(2), 0.0));
  };
  auto q0_of = [&](int g) {
    const int local = g - g0;
    if (local >= 0 && local < n_nodes) return q0[static_cast<size_t>(local)];
    const Quat<double>& v = base.Node(g).q0_GL;
    return Quat<P>(InP(v(0), 0.0), InP(v(1), 0.0), InP(v(2), 0.0), InP(v(3), 0.0));
  };
  auto touches_part = [&](int g) { return g - g0 >= 0 && g - g0 < n_nodes; };

  // The part interfaces' links that touch the part: their reference offset d0_L =
  // R(q0_O)ᵀ (p0_i − p0_a − r0_O) and frame c_i = q0_i* ⊗ q0_O (BuildPartInterface, with q0_O,
  // r0_O the outer element's curve at ξ) of the bowed p0, q0, by forward AD. ξ, the tributary
  // length and the nodes follow the stations alone (checked against the model at p + Δ).
  const auto links0 = base.InterfaceLinks();
  const auto& links1 = c1.views.interface_links;
  if (links0.size() != links1.size()) throw std::logic_error("bow derivative: the interface links differ");
  for (size_t i = 0; i < links0.size(); ++i) {
    const InterfaceLinkData &d0 = links0[i]->Data(), &d1 = links1[i]->Data();
    if (d0.nodes != d1.nodes || d0.xi != d1.xi || d0.length_m != d1.length_m)
      throw std::invalid_argument("it moves an interface link's nodes, place or length (" + d0.name + ")");
    if (!touches_part(d0.nodes[0]) && !touches_part(d0.nodes[1]) && !touches_part(d0.nodes[2])) continue;
    const Quat<P> qa = QuatNormalized<P>(q0_of(d0.nodes[1])), qb = QuatNormalized<P>(q0_of(d0.nodes[2]));
    const Quat<P> q0_o = part_interface::OuterFrame<P>(d0.xi, qa, qb);
    const Vec3<P> pa = p0_of(d0.nodes[1]);
    const Vec3<P> r0_o = part_interface::OuterPoint<P>(d0.xi, Vec3<P>(p0_of(d0.nodes[2]) - pa), qa, qb);
    const Vec3<P> d0_l = QuatToMatrix<P>(q0_o).transpose() * (p0_of(d0.nodes[0]) - pa - r0_o);
    const Quat<P> c_i = QuatMultiply<P>(QuatConjugate<P>(q0_of(d0.nodes[0])), q0_o);
    Link link;
    link.link = links0[i];
    for (int k = 0; k < 3; ++k) {
      RequireSame(Value(d0_l(k)), d0.d0_L(k), "interface offset");
      link.dd0_L(k) = Derivative(d0_l(k));
    }
    for (int k = 0; k < 4; ++k) {
      RequireSame(Value(c_i(k)), d0.c_i(k), "interface frame");
      link.dc_i(k) = Derivative(c_i(k));
    }
    links_.push_back(link);
  }

  // A seated start: every node moves by the seating shift, minus the mean of the seated
  // bands' (clearance ≤ 0) reference centres' offsets from the bore centreline
  // (ShotModel::SeatingShift); the centres' derivative by forward AD through their material
  // point on the bowed reference (zero on another part), the centreline's at t0 in
  // SeatingShiftDerivative.
  if (base_spec.initial.seated && base.GetBore())
    for (const BandContact* band : base.Bands()) {
      if (band->Params().clearance_m > 0.0) continue;
      const MaterialPoint& mp = band->Params().point;
      auto at_rest = [&](int g) {
        const Vec3<P> zero(InP(0.0, 0.0), InP(0.0, 0.0), InP(0.0, 0.0));
        return NodeKinematics<P>{p0_of(g), zero, q0_of(g), zero};
      };
      const Vec3<P> c = MaterialPointKinematics<P>(mp, at_rest(mp.nodes[0]), at_rest(mp.nodes[1])).r_G;
      const Vec3<double> c_mesh =
          MaterialPointKinematics<double>(mp, base.ReferenceKinematics(mp.nodes[0]), base.ReferenceKinematics(mp.nodes[1])).r_G;
      SeatedBand seated;
      for (int k = 0; k < 3; ++k) {
        RequireSame(Value(c(k)), c_mesh(k), "band centre");
        seated.dc_G(k) = Derivative(c(k));
      }
      seated.x_m = c_mesh(0);
      seated_.push_back(seated);
    }

  // s0 = ∂y0/∂p (ShotModel::InitialState: p = p0, v = v0 + Ω e_x × (0, p_y, p_z) + ω0 × (p − cg),
  // q = q0, ω_L = R(q0)ᵀ (Ω e_x + ω0)); the masses do not move, so δcg = Σ m δp0 / M.
  const InitialSpec& init = base_spec.initial;
  const Vec3<double> spin(init.spin_rate_rad_s, 0, 0);
  const Vec3<double> w0(init.angular_velocity_x_rad_s, init.angular_velocity_y_rad_s, init.angular_velocity_z_rad_s);
  spin_ = spin;
  w0_ = w0;
  double mass = 0.0;
  Vec3<double> dcg = Vec3<double>::Zero();
  for (int g = 0; g < base.NodeCount(); ++g) mass += base.Node(g).mass_kg;
  for (int i = 0; i < n_nodes; ++i) dcg += pm.nodes[static_cast<size_t>(i)].mass_kg * dp[static_cast<size_t>(i)];
  dcg /= mass;
  s0_.assign(static_cast<size_t>(base.Size()), 0.0);
  Vec3<P> rate;
  for (int k = 0; k < 3; ++k) rate(k) = InP((spin + w0)(k), 0.0);
  for (int g = 0; g < base.NodeCount(); ++g) {
    double* sn = s0_.data() + kNodeStateSize * g;
    const int local = g - g0;
    const bool on_part = local >= 0 && local < n_nodes;
    const Vec3<double> d = on_part ? dp[static_cast<size_t>(local)] : Vec3<double>::Zero();
    const Vec3<double> dv = spin.cross(Vec3<double>(0, d(1), d(2))) + w0.cross(d - dcg);
    for (int k = 0; k < 3; ++k) {
      sn[off::kPosition + k] = d(k);
      sn[off::kVelocity + k] = dv(k);
    }
    if (!on_part) continue;
    const Quat<P>& q = q0[static_cast<size_t>(local)];
    const Vec3<P> w_l = QuatToMatrix<P>(q).transpose() * rate;
    for (int k = 0; k < 4; ++k) sn[off::kOrientation + k] = Derivative(q(k));
    for (int k = 0; k < 3; ++k) sn[off::kAngularVelocity + k] = Derivative(w_l(k));
  }
}

void BowDerivative::AddParameterDerivative(double scale, std::span<const double> y, std::span<double> r) const {
  for (const Element& e : elements_) {
    const ElementLoads dl = ElementLoadsReferenceDerivative(e.data, e.derivative, GatherElementState(y, e.a, e.b),
                                                            GatherElementRates(y, e.a, e.b));
    // The beam's residual is −loads on the rows [v_a, v_b, ω_a, ω_b] (BeamContribution).
    int i = 0;
    for (int block : {off::kVelocity, off::kAngularVelocity})
      for (int n : {e.a, e.b})
        for (int k = 0; k < 3; ++k) r[static_cast<size_t>(StateRow(n, block, k))] -= scale * dl(i++);
  }
  for (const ConstantRow& c : pin_rows_) r[c.row] += scale * c.value;
  // The links' loads on the rows [v, ω] of their nodes, with residual −loads (LoadContribution).
  std::array<NodeKinematics<double>, 3> x;
  std::array<NodeWrench<double>, 3> dw;
  for (const Link& l : links_) {
    const auto nodes = l.link->Data().nodes;
    for (size_t k = 0; k < 3; ++k) x[k] = GatherNode(y, nodes[k]);
    l.link->ReferenceDerivative(x, l.dd0_L, l.dc_i, dw);
    for (size_t k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        r[static_cast<size_t>(StateRow(nodes[k], off::kVelocity, c))] -= scale * dw[k].f_G(c);
        r[static_cast<size_t>(StateRow(nodes[k], off::kAngularVelocity, c))] -= scale * dw[k].m_L(c);
      }
  }
}

Vec3<double> BowDerivative::SeatingShiftDerivative(double t0) const {
  if (seated_.empty()) return Vec3<double>::Zero();
  // shift = −mean(c_yz − centre(c_x)): δ(centre) = slope δc_x (one-sided at a profile's row).
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const SeatedBand& b : seated_) sum += b.dc_G.tail<2>() - base_.GetBore()->Centreline(t0, b.x_m).slope * b.dc_G(0);
  const double count = static_cast<double>(seated_.size());
  return {0.0, -sum(0) / count, -sum(1) / count};
}

void BowDerivative::AddSeatingShift(double t0, std::span<double> s0) const {
  const Vec3<double> ds = SeatingShiftDerivative(t0);
  if (ds.isZero(0.0)) return;
  // Every node's p = p0 + shift, v = v0 + Ω e_x × (0, p_y, p_z) + ω0 × (p − cg), cg without the shift.
  const Vec3<double> dv = spin_.cross(Vec3<double>(0, ds(1), ds(2))) + w0_.cross(ds);
  for (int g = 0; g < base_.NodeCount(); ++g) {
    double* sn = s0.data() + kNodeStateSize * g;
    for (int k = 0; k < 3; ++k) {
      sn[off::kPosition + k] += ds(k);
      sn[off::kVelocity + k] += dv(k);
    }
  }
}

void BowDerivative::InitialSensitivity(double t0, std::span<double> s0, std::span<double> sp0) const {
  const auto n = static_cast<size_t>(base_.Size());
  std::copy(s0_.begin(), s0_.end(), s0.begin());
  AddSeatingShift(t0, s0);
  std::vector<double> y0(n), yp0(n);
  base_.InitialState(t0, y0, yp0);
  InitialRateSensitivity(
      base_, t0, y0, yp0, s0, [this](std::span<const double> y, std::span<double> r) { AddParameterDerivative(1.0, y, r); },
      sp0);
}

std::unique_ptr<const DaeSystem> BowTangentSystem(std::shared_ptr<const BowDerivative> derivative, double step,
                                                  double t0) {
  const ShotModel& base = derivative->Base();
  const auto n = static_cast<size_t>(base.Size());
  std::vector<double> s0(n), sp0(n);
  derivative->InitialSensitivity(t0, s0, sp0);
  return std::make_unique<const StartedTangentSystem>(
      base,
      [derivative, step](double t, std::span<const double> y, std::span<const double> yp, std::span<double> r) {
        if (const EvalStatus st = derivative->Base().Residual(t, y, yp, r); st != EvalStatus::kOk) return st;
        derivative->AddParameterDerivative(step, y, r);
        return EvalStatus::kOk;
      },
      std::move(s0), std::move(sp0), step, t0);
}

}  // namespace shotdyn
