#include "models/contact/band_contact.h"

#include <algorithm>
#include <cmath>

#include "models/loads/body_point.h"
#include "models/loads/smooth.h"

namespace shotdyn {
namespace {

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

}  // namespace

BandContact::BandContact(BandContactParams params, std::shared_ptr<const Bore> bore)
    : p_(std::move(params)), bore_(std::move(bore)) {}

std::string BandContact::ChannelName(int i) const {
  static const char* kNames[] = {"normal_force_N", "penetration_m", "friction_torque_N_m", "friction_force_N",
                                 "friction_power_W"};
  return "band." + p_.name + "." + kNames[i];
}

template <class S>
BandContact::Detail<S> BandContact::Evaluate(double t, const std::array<NodeKinematics<S>, 2>& x,
                                             std::array<NodeWrench<S>, 2>& out) const {
  using std::sqrt;
  const BodyPoint<S> pt = MaterialPointKinematics<S>(p_.point, x[0], x[1]);
  const double x0 = ValueOf(pt.r_G(0));
  const BoreSample b = bore_->Centreline(t, x0);
  // Offset from the centreline, with the centreline followed along x to first order.
  const S dx = pt.r_G(0) - x0;
  const S ey = pt.r_G(1) - (b.centre_m(0) + b.slope(0) * dx);
  const S ez = pt.r_G(2) - (b.centre_m(1) + b.slope(1) * dx);
  const double eps = p_.smoothing_m;
  const S e = sqrt(ey * ey + ez * ez + S(1e-6 * eps * eps));  // |e| regularised 1e-3 ε at e = 0
  const S uy = ey / e, uz = ez / e;
  const S near = SmoothRamp<S>(e - p_.clearance_m, eps), far = SmoothRamp<S>(-e - p_.clearance_m, eps);
  const S f_near = p_.stiffness * PositivePower<S>(near, p_.exponent);
  const S f_far = p_.stiffness * PositivePower<S>(far, p_.exponent);
  const S in_contact = SmoothStep<S>(e - p_.clearance_m, eps);
  // Leaving the muzzle: the band's forces fade over an eighth of its width.
  const S on = SmoothStep<S>(S(bore_->MuzzleX_m()) - pt.r_G(0), std::max(0.125 * p_.width_m, 1e-6));
  // Radial approach rate relative to the (possibly moving, inclined) centreline.
  const S edy = pt.v_G(1) - b.rate_m_s(0) - b.slope(0) * pt.v_G(0);
  const S edz = pt.v_G(2) - b.rate_m_s(1) - b.slope(1) * pt.v_G(0);
  // Dashpot on each side that touches (half each when both do), each side's push kept ≥ 0:
  // F = f_el · r(1 + f_d / f_el) with r a smooth max(·, 0) of width 0.05, so a band that
  // separates fast never pulls on the bore, and F → f_el + f_d wherever |f_d| ≪ f_el.
  const S approach = uy * edy + uz * edz;
  const S near_touch = in_contact, far_touch = SmoothStep<S>(-e - p_.clearance_m, eps);
  const double c_side = p_.clearance_m < 0.0 ? 0.5 * p_.damping_n_s_m : p_.damping_n_s_m;
  auto side = [&](const S& f_el, const S& f_damp) -> S {  // -> S: an AD expression would outlive its operands
    return f_el * SmoothRamp<S>(S(1) + f_damp / (f_el + S(1e-30)), 0.05);
  };
  const S f_side_near = side(f_near, c_side * near_touch * approach);
  const S f_side_far = side(f_far, -c_side * far_touch * approach);
  const S radial = (f_side_near - f_side_far) * on;
  Vec3<S> f_G(S(0), -radial * uy, -radial * uz);
  const S normal = (f_side_near + f_side_far + p_.seat_force_n) * on;
  // Friction (docs/firing.md §3): N splits into the net one-sided push on the wall,
  // P = F u, at the contact point, N_p = |P| (smoothed by δ), and a uniform ring N_r = N − N_p
  // (seat force and the two sides' common push), so N_r ≥ seat · on and N_r + N_p = N.
  const double delta_n = 1e-6 * p_.stiffness * std::pow(eps, p_.exponent) + 1e-12;
  const Vec3<S> push(S(0), radial * uy, radial * uz);
  const S push_abs = sqrt(push.squaredNorm() + S(delta_n * delta_n));
  const S n_point = push_abs - S(delta_n), n_ring = normal - n_point;
  const Vec3<S> d_G = push / push_abs;  // towards the contact point, unit wherever N_p ≫ δ
  const S groove = p_.grooves_turn ? p_.twist.Rate<S>(pt.r_G(0)) * pt.v_G(0) : S(0);  // Ω_g [rad/s]
  const double v_s = p_.slip_velocity_m_s, mu_a = p_.friction_axial, mu_c = p_.friction_circumferential;
  // Ring: every element of the ring slips axially with v_x and circumferentially with
  // (ω_x − Ω_g) r; the ring's net transverse friction is zero.
  const S ring_sa = pt.v_G(0), ring_sc = (pt.w_G(0) - groove) * p_.radius_m;
  const Friction<S> ring = Coulomb<S>(n_ring, ring_sa, ring_sc, mu_a, mu_c, v_s, p_.grooves_turn);
  // Point: the contact point q = c + ℓ, ℓ = r d, slips against the wall (moving with the
  // centreline, and turning at Ω_g for a slipping band) with s = v_c + ω × ℓ − v_wall,
  // taken in the wall's tangent plane (e_x, e_θ = e_x × d).
  const Vec3<S> e_theta(S(0), -d_G(2), d_G(1));
  const Vec3<S> lever = d_G * S(p_.radius_m);
  const Vec3<S> v_c = pt.v_G + pt.w_G.cross(lever);
  const S sa = v_c(0);
  const S wall_y = b.rate_m_s(0) + b.slope(0) * v_c(0), wall_z = b.rate_m_s(1) + b.slope(1) * v_c(0);
  const S sc = (v_c(1) - wall_y) * e_theta(1) + (v_c(2) - wall_z) * e_theta(2) -
               groove * p_.radius_m * e_theta.squaredNorm();
  const Friction<S> point = Coulomb<S>(n_point, sa, sc, mu_a, mu_c, v_s, p_.grooves_turn);
  const Vec3<S> f_point = Vec3<S>::UnitX() * point.f_a + e_theta * point.f_c;
  f_G(0) = ring.f_a;
  f_G += f_point;
  Vec3<S> m_G = lever.cross(f_point);
  m_G(0) += ring.f_c * p_.radius_m;
  const S torque = m_G(0);
  const Vec3<S> f_friction = f_point + Vec3<S>::UnitX() * ring.f_a;
  // Friction power against the wall (against the band for a slipping band's s_c): f·s ≤ 0.
  const S power = ring.f_a * ring_sa + ring.f_c * ring_sc + point.f_a * sa + point.f_c * sc;
  if (p_.tilt_stiffness_n_m_rad > 0.0) {
    const Vec3<S> a_G = pt.R_GL * p_.axis_L.cast<S>();
    const Vec3<double> tangent = Vec3<double>(1.0, b.slope(0), b.slope(1)).normalized();
    m_G += (p_.tilt_stiffness_n_m_rad * in_contact * on) * a_G.cross(tangent.cast<S>());
  }
  out = {};
  AddAtMaterialPoint<S>(out, p_.point, x[0], x[1], pt, f_G, m_G);
  return {radial, (e - p_.clearance_m), torque, sqrt(f_friction.squaredNorm() + S(1e-30)), power};
}

template <class S>
void BandContact::Compute(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const {
  (void)Evaluate<S>(t, x, out);
}

template void BandContact::Compute<double>(double, const std::array<NodeKinematics<double>, 2>&,
                                           std::array<NodeWrench<double>, 2>&) const;
template void BandContact::Compute<BandContact::Ad>(double, const std::array<NodeKinematics<BandContact::Ad>, 2>&,
                                                    std::array<NodeWrench<BandContact::Ad>, 2>&) const;

void BandContact::Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const {
  std::array<NodeWrench<double>, 2> w;
  const Detail<double> d = Evaluate<double>(t, {x[0], x[1]}, w);
  out[0] = d.normal;
  out[1] = d.penetration;
  out[2] = d.torque;
  out[3] = d.friction_force;
  out[4] = d.friction_power;
}

}  // namespace shotdyn
