#include "models/contact/band_contact.h"

#include <algorithm>
#include <cmath>

#include "models/loads/body_point.h"
#include "models/loads/smooth.h"

namespace shotdyn {

BandContact::BandContact(BandContactParams params, std::shared_ptr<const Bore> bore)
    : p_(std::move(params)), bore_(std::move(bore)) {}

std::string BandContact::ChannelName(int i) const {
  static const char* kNames[] = {"normal_force_N", "penetration_m", "friction_torque_N_m"};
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
  f_G(0) = -p_.friction_axial * normal * SmoothSign<S>(pt.v_G(0), p_.slip_velocity_m_s);
  // Circumferential friction torque about x_G, against the grooves' rate (slipping band) or 0.
  const S groove = p_.grooves_turn ? p_.twist.Rate<S>(pt.r_G(0)) * pt.v_G(0) : S(0);
  const S slip = (pt.w_G(0) - groove) * p_.radius_m;
  const S torque = -p_.friction_circumferential * normal * p_.radius_m * SmoothSign<S>(slip, p_.slip_velocity_m_s);
  Vec3<S> m_G(torque, S(0), S(0));
  if (p_.tilt_stiffness_n_m_rad > 0.0) {
    const Vec3<S> a_G = pt.R_GL * p_.axis_L.cast<S>();
    const Vec3<double> tangent = Vec3<double>(1.0, b.slope(0), b.slope(1)).normalized();
    m_G += (p_.tilt_stiffness_n_m_rad * in_contact * on) * a_G.cross(tangent.cast<S>());
  }
  out = {};
  AddAtMaterialPoint<S>(out, p_.point, x[0], x[1], pt, f_G, m_G);
  return {radial, (e - p_.clearance_m), torque};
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
}

}  // namespace shotdyn
