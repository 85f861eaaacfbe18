#pragma once
// BandContact: one band (driving band, front band / bourrelet, obturator) of a part
// against the bore (docs/firing.md §3).
//
// The band centre is a material point of its part at the band's station (offset off the
// principal axis), carried by the element under it (models/loads/material_point.h); the
// force law (normal with clearance or interference, damping, tilt moment, friction with the
// groove rate) is in models/contact/band_force_law.h, evaluated here against the rigid Bore.

#include <array>
#include <memory>
#include <string>

#include "lib/io/case_spec.h"
#include "models/contact/band_force_law.h"
#include "models/contact/bore.h"
#include "models/contact/rifling.h"
#include "models/loads/autodiff_load.h"
#include "models/loads/material_point.h"

namespace shotdyn {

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
  /// Compute with the band centre's offset off the axis given apart from the params' (its
  /// derivative: models/sensitivity/band_offset_derivative.h); S = double or ParameterDual.
  template <class S>
  void ComputeAt(double t, const std::array<NodeKinematics<S>, 2>& x, const Vec3<S>& offset_L,
                 std::array<NodeWrench<S>, 2>& out) const;

 private:
  template <class S>
  struct Detail {
    S normal, penetration, torque, friction_force, friction_power;
  };
  template <class S, class O>
  Detail<S> Evaluate(double t, const std::array<NodeKinematics<S>, 2>& x, const Vec3<O>& offset_L,
                     std::array<NodeWrench<S>, 2>& out) const;

  BandContactParams p_;
  std::shared_ptr<const Bore> bore_;
};

}  // namespace shotdyn
