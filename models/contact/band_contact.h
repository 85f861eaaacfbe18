#pragma once
// BandContact: one band (driving band, front band / bourrelet, obturator) of a part
// against the bore (docs/firing.md §3).
//
// The band centre c is a material point of its part at the band's station (offset off the
// principal axis), carried by the element under it (models/loads/material_point.h). Its radial offset from the bore centreline e = |c⊥ − b(x)| gives the
// normal force of a two-sided power law smoothed at contact onset,
//     F(e) = k [h(e − c)ⁿ − h(−e − c)ⁿ],   h(s) = ε ln(1 + e^{s/ε}) ≈ max(s, 0),
// which is the near-side law k (e − c)ⁿ beyond a clearance c > 0, and for an interference
// fit (c < 0) also the far side pushing back, so the band is centred with stiffness
// ≈ 2 n k |c|ⁿ⁻¹ and F is odd and smooth through e = 0. A dashpot acts on the radial
// approach rate while in contact. The tilt of the band axis from the bore's tangent meets
// a restoring moment k_θ (a × t) while in contact. Regularised Coulomb friction µ N
// tanh(|s|/v_s) along −ŝ acts on two parts of N = F_near + F_far + seat force: the net
// one-sided push |F| at the contact point on the wall (c + r u), against that point's slip
// (axial, from spin, transverse), with its moment about the node; and the rest, a uniform
// ring, axially and circumferentially (no net transverse force). The wall is at rest, or
// turns at the groove rate k(x) v_x for a slipping band in a rifled bore. Every force
// fades out smoothly as the band passes the muzzle.

#include <array>
#include <memory>
#include <string>

#include "lib/io/case_spec.h"
#include "models/contact/bore.h"
#include "models/contact/rifling.h"
#include "models/loads/autodiff_load.h"
#include "models/loads/material_point.h"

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

class BandContact final : public AutoDiffLoad<BandContact, 2> {
 public:
  BandContact(BandContactParams params, std::shared_ptr<const Bore> bore);
  [[nodiscard]] std::string Name() const override { return "band '" + p_.name + "'"; }
  [[nodiscard]] std::span<const int> Nodes() const override { return p_.point.nodes; }
  [[nodiscard]] int ChannelCount() const override { return 5; }
  [[nodiscard]] std::string ChannelName(int i) const override;
  /// normal force [N], radial offset e − c beyond the clearance [m], friction torque about x_G [N m],
  /// friction force magnitude |f| (ring + contact point) [N], friction power against the wall [W] (≤ 0).
  void Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const override;
  [[nodiscard]] const BandContactParams& Params() const { return p_; }

  template <class S>
  void Compute(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const;

 private:
  template <class S>
  struct Detail {
    S normal, penetration, torque, friction_force, friction_power;
  };
  template <class S>
  Detail<S> Evaluate(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const;

  BandContactParams p_;
  std::shared_ptr<const Bore> bore_;
};

}  // namespace shotdyn
