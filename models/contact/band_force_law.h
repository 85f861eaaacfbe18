#pragma once
// The band force law (docs/firing.md §3), written once against a "wall": the bore surface at
// the band as one of two sources gives it. BandContact (band_contact.h) evaluates it against
// the rigid Bore (RigidBoreWall below: the centreline sampled in double at the band's x and
// followed along x to first order, a wall at rest or moving transversely as the bore does);
// BandBarrelContact (models/coupling/band_barrel_contact.h) against a flexible, recoiling
// barrel's element under the band (every quantity a function of the state, the wall's own
// axial, transverse and spin velocities included).
//
// The law: the band centre c is a material point of its part. Its radial offset from the bore
// centreline e = |c⊥ − b(x)| gives the normal force of a two-sided power law smoothed at
// contact onset,
//     F(e) = k [h(e − c)ⁿ − h(−e − c)ⁿ],   h(s) = ε ln(1 + e^{s/ε}) ≈ max(s, 0),
// which is the near-side law k (e − c)ⁿ beyond a clearance c > 0, and for an interference
// fit (c < 0) also the far side pushing back, so the band is centred with stiffness
// ≈ 2 n k |c|ⁿ⁻¹ and F is odd and smooth through e = 0. A dashpot acts on the radial
// approach rate while in contact. The tilt of the band axis from the bore's tangent meets
// a restoring moment k_θ (a × t) while in contact. Regularised Coulomb friction µ N
// tanh(|s|/v_s) along −ŝ acts on two parts of N = F_near + F_far + seat force: the net
// one-sided push |F| at the contact point on the wall (c + r u), against that point's slip
// (axial, from spin, transverse), with its moment about the band centre; and the rest, a
// uniform ring, axially and circumferentially (no net transverse force). The wall turns at
// the groove rate k(x) v_x relative to it for a slipping band in a rifled bore. Every force
// fades out smoothly as the band passes the muzzle.
//
// A Wall<S> gives, for the band's point pt (models/loads/body_point.h):
//   Offset(r, ey, ez)           c⊥ − b(x): the band centre's offset from the centreline
//   Muzzle(r)                   x_muzzle − r_x, the distance left to the muzzle
//   Approach(v, edy, edz)       the offset's rate
//   GrooveRate(pt, twist)       Ω_g = k(x) × (the band's axial speed along the wall) [rad/s]
//   RingSlip(pt, groove, r, sa, sc)            the ring's axial and circumferential slip
//   PointSlip(v_c, lever, e_θ, groove, r, sa, sc)  the contact point's, in the wall's tangent plane
//   Tangent()                   the centreline's unit tangent
// Each in the arithmetic the rigid bore always used, so BandContact is unchanged bit for bit.

#include <algorithm>
#include <cmath>
#include <string>

#include "models/contact/bore.h"
#include "models/contact/rifling.h"
#include "models/loads/body_point.h"
#include "models/loads/material_point.h"
#include "models/loads/smooth.h"

namespace shotdyn {

struct BandContactParams {
  std::string name;
  MaterialPoint point;                           ///< the band centre on the mesh
  Vec3<double> axis_L = Vec3<double>::UnitX();   ///< band axis in local axes (unit; tilted)
  double clearance_m = 0.0, stiffness = 0.0, exponent = 1.0, damping_n_s_m = 0.0;
  double tilt_stiffness_n_m_rad = 0.0, width_m = 0.0, radius_m = 0.0;
  double friction_axial = 0.0, friction_circumferential = 0.0, seat_force_n = 0.0;
  double smoothing_m = 1e-6, slip_velocity_m_s = 0.1;
  bool grooves_turn = false;  ///< slipping band in a rifled bore: friction against k(x) v_x
  TwistLaw twist;
};

/// What the law puts on the band centre (f_G, and m_G about it, both in G) and its outputs.
template <class S>
struct BandLawResult {
  Vec3<S> f_G, m_G;
  S normal, penetration, torque, friction_force, friction_power;
};

/// The rigid Bore's wall at the band: the centreline sampled at x₀ = the band's x (in double)
/// and followed along x to first order, the wall at rest axially and moving transversely at
/// the sample's rate.
template <class S>
struct RigidBoreWall {
  BoreSample b;
  double x0, muzzle_x;
  void Offset(const Vec3<S>& r, S& ey, S& ez) const {
    const S dx = r(0) - x0;
    ey = r(1) - (b.centre_m(0) + b.slope(0) * dx);
    ez = r(2) - (b.centre_m(1) + b.slope(1) * dx);
  }
  S Muzzle(const Vec3<S>& r) const { return S(muzzle_x) - r(0); }
  void Approach(const Vec3<S>& v, S& edy, S& edz) const {
    edy = v(1) - b.rate_m_s(0) - b.slope(0) * v(0);
    edz = v(2) - b.rate_m_s(1) - b.slope(1) * v(0);
  }
  S GrooveRate(const BodyPoint<S>& pt, const TwistLaw& twist) const { return twist.Rate<S>(pt.r_G(0)) * pt.v_G(0); }
  template <class R>  // R = double, or S for a derivative in the band radius (BandForceLawAt)
  void RingSlip(const BodyPoint<S>& pt, const S& groove, const R& radius, S& sa, S& sc) const {
    sa = pt.v_G(0);
    sc = (pt.w_G(0) - groove) * radius;
  }
  template <class R>
  void PointSlip(const Vec3<S>& v_c, const Vec3<S>& /*lever*/, const Vec3<S>& e_theta, const S& groove, const R& radius,
                 S& sa, S& sc) const {
    sa = v_c(0);
    const S wall_y = b.rate_m_s(0) + b.slope(0) * v_c(0), wall_z = b.rate_m_s(1) + b.slope(1) * v_c(0);
    sc = (v_c(1) - wall_y) * e_theta(1) + (v_c(2) - wall_z) * e_theta(2) - groove * radius * e_theta.squaredNorm();
  }
  Vec3<S> Tangent() const { return Vec3<double>(1.0, b.slope(0), b.slope(1)).normalized().cast<S>(); }
};

namespace band_law_detail {

/// Regularised Coulomb friction of normal force N on the slip (s_a axial, s_c circumferential),
/// f = −N (µ_a φ_a s_a, µ_c φ_c s_c). One surface (smooth or engraved bore): µ N tanh(|s|/v_s)
/// along −ŝ, φ_a = φ_c = tanh(|s|/v_s)/|s| with |s| = √(s_a² + s_c² + (10⁻³ v_s)²), smooth
/// through s = 0. Two surfaces (a slipping band: the band slides axially on the bore, the shot
/// turns inside the band): each on its own, φ = tanh(s/v_s)/s. Either way the power f·s ≤ 0.
template <class S>
struct Friction {
  S f_a, f_c;
};
template <class S>
Friction<S> Coulomb(const S& normal, const S& s_a, const S& s_c, double mu_a, double mu_c, double v_s, bool two_surfaces) {
  using std::sqrt;
  if (two_surfaces)
    return {-mu_a * normal * SmoothSign<S>(s_a, v_s), -mu_c * normal * SmoothSign<S>(s_c, v_s)};
  const S s = sqrt(s_a * s_a + s_c * s_c + S(1e-6 * v_s * v_s));
  const S phi = normal * SmoothSign<S>(s, v_s) / s;
  return {-mu_a * phi * s_a, -mu_c * phi * s_c};
}

}  // namespace band_law_detail

/// The law for band parameters p at the band's point pt against `wall`, with the clearance
/// and the band radius given apart (R = double: p's own; R = S: their derivative carried by
/// a dual number, models/sensitivity/band_clearance_derivative.h, against a wall whose slip
/// functions take an S radius). The side of an interference fit (the sign of p.clearance_m)
/// stays p's.
template <class S, class R, class Wall>
BandLawResult<S> BandForceLawAt(const BandContactParams& p, const BodyPoint<S>& pt, const Wall& wall, const R& clearance,
                                const R& radius) {
  using std::sqrt;
  using band_law_detail::Coulomb;
  using band_law_detail::Friction;
  S ey, ez;
  wall.Offset(pt.r_G, ey, ez);
  const double eps = p.smoothing_m;
  const S e = sqrt(ey * ey + ez * ez + S(1e-6 * eps * eps));  // |e| regularised 1e-3 ε at e = 0
  const S uy = ey / e, uz = ez / e;
  const S near = SmoothRamp<S>(e - clearance, eps), far = SmoothRamp<S>(-e - clearance, eps);
  const S f_near = p.stiffness * PositivePower<S>(near, p.exponent);
  const S f_far = p.stiffness * PositivePower<S>(far, p.exponent);
  const S in_contact = SmoothStep<S>(e - clearance, eps);
  // Leaving the muzzle: the band's forces fade over an eighth of its width.
  const S on = SmoothStep<S>(wall.Muzzle(pt.r_G), std::max(0.125 * p.width_m, 1e-6));
  // Radial approach rate relative to the (possibly moving, inclined) centreline.
  S edy, edz;
  wall.Approach(pt.v_G, edy, edz);
  // Dashpot on each side that touches (half each when both do), each side's push kept ≥ 0:
  // F = f_el · r(1 + f_d / f_el) with r a smooth max(·, 0) of width 0.05, so a band that
  // separates fast never pulls on the bore, and F → f_el + f_d wherever |f_d| ≪ f_el.
  const S approach = uy * edy + uz * edz;
  const S near_touch = in_contact, far_touch = SmoothStep<S>(-e - clearance, eps);
  const double c_side = p.clearance_m < 0.0 ? 0.5 * p.damping_n_s_m : p.damping_n_s_m;
  auto side = [&](const S& f_el, const S& f_damp) -> S {  // -> S: an AD expression would outlive its operands
    return f_el * SmoothRamp<S>(S(1) + f_damp / (f_el + S(1e-30)), 0.05);
  };
  const S f_side_near = side(f_near, c_side * near_touch * approach);
  const S f_side_far = side(f_far, -c_side * far_touch * approach);
  const S radial = (f_side_near - f_side_far) * on;
  BandLawResult<S> out;
  out.f_G = Vec3<S>(S(0), -radial * uy, -radial * uz);
  const S normal = (f_side_near + f_side_far + p.seat_force_n) * on;
  // Friction (docs/firing.md §3): N splits into the net one-sided push on the wall,
  // P = F u, at the contact point, N_p = |P| (smoothed by δ), and a uniform ring N_r = N − N_p
  // (seat force and the two sides' common push), so N_r ≥ seat · on and N_r + N_p = N.
  const double delta_n = 1e-6 * p.stiffness * std::pow(eps, p.exponent) + 1e-12;
  const Vec3<S> push(S(0), radial * uy, radial * uz);
  const S push_abs = sqrt(push.squaredNorm() + S(delta_n * delta_n));
  const S n_point = push_abs - S(delta_n), n_ring = normal - n_point;
  const Vec3<S> d_G = push / push_abs;  // towards the contact point, unit wherever N_p ≫ δ
  const S groove = p.grooves_turn ? wall.GrooveRate(pt, p.twist) : S(0);  // Ω_g [rad/s]
  const double v_s = p.slip_velocity_m_s, mu_a = p.friction_axial, mu_c = p.friction_circumferential;
  // Ring: every element of the ring slips axially with v_x and circumferentially with
  // (ω_x − Ω_g) r, both relative to the wall; the ring's net transverse friction is zero.
  S ring_sa, ring_sc;
  wall.RingSlip(pt, groove, radius, ring_sa, ring_sc);
  const Friction<S> ring = Coulomb<S>(n_ring, ring_sa, ring_sc, mu_a, mu_c, v_s, p.grooves_turn);
  // Point: the contact point q = c + ℓ, ℓ = r d, slips against the wall (moving with the
  // centreline, and turning at Ω_g for a slipping band) with s = v_c + ω × ℓ − v_wall,
  // taken in the wall's tangent plane (e_x, e_θ = e_x × d).
  const Vec3<S> e_theta(S(0), -d_G(2), d_G(1));
  const Vec3<S> lever = d_G * S(radius);
  const Vec3<S> v_c = pt.v_G + pt.w_G.cross(lever);
  S sa, sc;
  wall.PointSlip(v_c, lever, e_theta, groove, radius, sa, sc);
  const Friction<S> point = Coulomb<S>(n_point, sa, sc, mu_a, mu_c, v_s, p.grooves_turn);
  const Vec3<S> f_point = Vec3<S>::UnitX() * point.f_a + e_theta * point.f_c;
  out.f_G(0) = ring.f_a;
  out.f_G += f_point;
  out.m_G = lever.cross(f_point);
  out.m_G(0) += ring.f_c * radius;
  out.torque = out.m_G(0);
  const Vec3<S> f_friction = f_point + Vec3<S>::UnitX() * ring.f_a;
  // Friction power against the wall (against the band for a slipping band's s_c): f·s ≤ 0.
  out.friction_power = ring.f_a * ring_sa + ring.f_c * ring_sc + point.f_a * sa + point.f_c * sc;
  if (p.tilt_stiffness_n_m_rad > 0.0) {
    const Vec3<S> a_G = pt.R_GL * p.axis_L.cast<S>();
    out.m_G += (p.tilt_stiffness_n_m_rad * in_contact * on) * a_G.cross(wall.Tangent());
  }
  out.normal = radial;
  out.penetration = e - clearance;
  out.friction_force = sqrt(f_friction.squaredNorm() + S(1e-30));
  return out;
}

/// The law for band parameters p at the band's point pt against `wall`.
template <class S, class Wall>
BandLawResult<S> BandForceLaw(const BandContactParams& p, const BodyPoint<S>& pt, const Wall& wall) {
  return BandForceLawAt<S, double>(p, pt, wall, p.clearance_m, p.radius_m);
}

}  // namespace shotdyn
