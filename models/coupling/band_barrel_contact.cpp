#include "models/coupling/band_barrel_contact.h"

#include <algorithm>
#include <stdexcept>

#include "models/coupling/action_reaction.h"
#include "models/coupling/moving_station.h"
#include "models/loads/material_point.h"

namespace shotdyn {
namespace {

/// The barrel's wall at the band (band_force_law.h's Wall): the station st of the element under
/// the band, the muzzle's current x, the element's reference x range (grooves fixed in the barrel).
template <class S>
struct BarrelWall {
  const BeamStation<S>& st;
  const Vec3<S>& c_G;  // the band centre
  S muzzle_x;
  double ref_a, ref_b;

  /// The wall's material velocity at a point q (the barrel section moving rigidly about r(ξ)).
  Vec3<S> WallVelocityAt(const Vec3<S>& q) const { return st.v_G + st.w_G.cross(q - st.r_G); }

  void Offset(const Vec3<S>& r, S& ey, S& ez) const {
    // The station sits at r_x to the Newton step's 4th-order error; follow the centreline
    // along x over what is left, as the rigid bore does over its sampling offset.
    const S dx = r(0) - st.r_G(0);
    ey = r(1) - (st.r_G(1) + st.slope(0) * dx);
    ez = r(2) - (st.r_G(2) + st.slope(1) * dx);
  }
  S Muzzle(const Vec3<S>& r) const { return muzzle_x - r(0); }
  void Approach(const Vec3<S>& v, S& edy, S& edz) const {
    edy = v(1) - st.rate(0) - st.slope(0) * v(0);
    edz = v(2) - st.rate(1) - st.slope(1) * v(0);
  }
  /// Ω_g = k(s) × (the band's axial speed relative to the barrel), s the band's station in the
  /// barrel's reference x.
  S GrooveRate(const BodyPoint<S>& pt, const TwistLaw& twist) const {
    const S s = S(ref_a) + st.xi * (ref_b - ref_a);
    return twist.Rate<S>(s) * (pt.v_G(0) - WallVelocityAt(pt.r_G)(0));
  }
  void RingSlip(const BodyPoint<S>& pt, const S& groove, double radius, S& sa, S& sc) const {
    sa = pt.v_G(0) - WallVelocityAt(pt.r_G)(0);
    sc = (pt.w_G(0) - st.w_G(0) - groove) * radius;
  }
  void PointSlip(const Vec3<S>& v_c, const Vec3<S>& lever, const Vec3<S>& e_theta, const S& groove, double radius,
                 S& sa, S& sc) const {
    // Contact point q = c + ℓ: its slip against the wall's material there, whose transverse
    // part is taken relative to sliding along the centreline's slope (as for the rigid bore:
    // wall_yz = rate + slope v_c,x there, with rate = v_wall,yz − slope v_wall,x here).
    const Vec3<S> q_rel_v = v_c - WallVelocityAt(c_G + lever);
    sa = q_rel_v(0);
    const S wall_y = st.slope(0) * q_rel_v(0), wall_z = st.slope(1) * q_rel_v(0);
    sc = (q_rel_v(1) - wall_y) * e_theta(1) + (q_rel_v(2) - wall_z) * e_theta(2) - groove * radius * e_theta.squaredNorm();
  }
  Vec3<S> Tangent() const {
    using std::sqrt;
    const Vec3<S> t(S(1), st.slope(0), st.slope(1));
    return t / sqrt(t.squaredNorm());
  }
};

}  // namespace

BandBarrelContact::BandBarrelContact(BandContactParams band, BeamPath barrel, double bore_radius_m, TwistLaw twist,
                                     std::array<int, 2> elements)
    : p_(std::move(band)), barrel_(std::move(barrel)), bore_radius_m_(bore_radius_m) {
  p_.twist = twist;
  const std::array<int, 2> range = barrel_.CheckedRange(elements, Name());
  first_ = range[0];
  last_ = range[1];
  if (!(bore_radius_m_ > 0.0)) throw std::invalid_argument(Name() + ": bore radius must be positive");
  fade_m_ = std::max(0.125 * p_.width_m, 1e-6);
}

std::array<int, 4> BandBarrelContact::SegmentNodes(int s) const {
  const auto& e = barrel_.Nodes(first_ + s);
  return {p_.point.nodes[0], p_.point.nodes[1], e[0], e[1]};
}

int BandBarrelContact::ActiveSegment(const EvalPoint& at) const {
  const BodyPoint<double> pt = MaterialPointKinematics<double>(p_.point, GatherNode(at.y, p_.point.nodes[0]),
                                                               GatherNode(at.y, p_.point.nodes[1]));
  const double x = pt.r_G(0);
  const int last_path = barrel_.ElementCount() - 1;
  if (x > barrel_.CurrentX_m(at.y, last_path, 1) + 40.0 * fade_m_) return -1;
  return barrel_.FindElement(at.y, x, first_, last_) - first_;
}

template <class S>
BandLawResult<S> BandBarrelContact::Evaluate(int s, const std::array<NodeKinematics<S>, 4>& x,
                                             std::array<NodeWrench<S>, 4>& out) const {
  const int e = first_ + s;
  const BodyPoint<S> pt = MaterialPointKinematics<S>(p_.point, x[0], x[1]);
  const BeamStation<S> st = BeamStationAt<S>(x[2], x[3], pt.r_G(0));
  // The muzzle's current x: the last element's b node when that is the one under the band
  // (exact), else this element's b node plus the reference distance to the muzzle (axial
  // strain between them, ~1e-4, moves the fade by 1e-4 of that distance; the band is then
  // more than an element from the muzzle and the fade is e^{-distance/fade} ≈ 0 anyway).
  const double ref_muzzle = barrel_.ReferenceX_m(barrel_.ElementCount() - 1)[1];
  const auto& ref = barrel_.ReferenceX_m(e);
  const BarrelWall<S> wall{st, pt.r_G, x[3].p_GN_G(0) + S(ref_muzzle - ref[1]), ref[0], ref[1]};
  const BandLawResult<S> law = BandForceLaw<S>(p_, pt, wall);
  // The reaction: −f at the band centre c, i.e. −f at the barrel's point r with −m − (c − r) × f.
  AddActionAndReaction<S>(p_.point, x, pt, st, law.f_G, law.m_G, out);
  return law;
}

template <class S>
void BandBarrelContact::Compute(int s, double /*t*/, const std::array<NodeKinematics<S>, 4>& x,
                                std::array<NodeWrench<S>, 4>& out) const {
  (void)Evaluate<S>(s, x, out);
}

void BandBarrelContact::Channels(double /*t*/, std::span<const double> y, std::span<double> out) const {
  std::fill(out.begin(), out.begin() + kChannels, 0.0);
  const int s = ActiveSegment(EvalPoint{0.0, y, {}});
  if (s < 0) return;
  std::array<NodeKinematics<double>, 4> x;
  const auto nodes = SegmentNodes(s);
  for (size_t k = 0; k < 4; ++k) x[k] = GatherNode(y, nodes[k]);
  std::array<NodeWrench<double>, 4> w;
  const BandLawResult<double> law = Evaluate<double>(s, x, w);
  out[0] = law.normal;
  out[1] = law.penetration;
  out[2] = law.torque;
  out[3] = law.friction_force;
  out[4] = law.friction_power;
}

template void BandBarrelContact::Compute<double>(int, double, const std::array<NodeKinematics<double>, 4>&,
                                                 std::array<NodeWrench<double>, 4>&) const;
template void BandBarrelContact::Compute<BandBarrelContact::Ad>(int, double,
                                                                const std::array<NodeKinematics<BandBarrelContact::Ad>, 4>&,
                                                                std::array<NodeWrench<BandBarrelContact::Ad>, 4>&) const;

}  // namespace shotdyn
