#pragma once
// RiflingCoupling: an engraved driving band that follows the grooves. The spin about
// the bore axis is tied to travel, ω_x = k(x) v_x, by a stiff torsional coupling of
// relaxation time τ: T = −(J/τ) s with slip s = ω_x − k(x) v_x, and the grooves'
// reaction on the travel F_x = +(J/τ) s k(x), so the pair only ever dissipates
// (power −(J/τ) s² ≤ 0). J is the shot's polar inertia; the spin then lags the grooves
// by τ ω̇ (≈ 1 rad/s at τ = 1 µs and ω̇ = 10⁶ rad/s²). Fades out past the muzzle.

#include <array>
#include <string>

#include "models/contact/rifling.h"
#include "models/loads/autodiff_load.h"
#include "models/loads/material_point.h"

namespace shotdyn {

class RiflingCoupling final : public AutoDiffLoad<RiflingCoupling, 2> {
 public:
  RiflingCoupling(std::string band, const MaterialPoint& point, TwistLaw twist, double coefficient_n_m_s,
                  double muzzle_x_m, double width_m);
  [[nodiscard]] std::string Name() const override { return "rifling at band '" + band_ + "'"; }
  [[nodiscard]] std::span<const int> Nodes() const override { return point_.nodes; }
  [[nodiscard]] int ChannelCount() const override { return 1; }
  [[nodiscard]] std::string ChannelName(int) const override { return "rifling_torque_N_m"; }
  void Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const override;

  template <class S>
  void Compute(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const;
  /// Compute with the band point's offset off the axis given apart from its own (its
  /// derivative: models/sensitivity/band_offset_derivative.h); S = double or ParameterDual.
  template <class S>
  void ComputeAt(double t, const std::array<NodeKinematics<S>, 2>& x, const Vec3<S>& offset_L,
                 std::array<NodeWrench<S>, 2>& out) const;
  [[nodiscard]] const std::string& Band() const { return band_; }

 private:
  template <class S, class O>
  void ComputeWith(const std::array<NodeKinematics<S>, 2>& x, const Vec3<O>& offset_L,
                   std::array<NodeWrench<S>, 2>& out) const;
  /// The grooves' torque about x_G on the band, faded out past the muzzle.
  template <class S>
  S Torque(const BodyPoint<S>& pt, const S& k) const;

  std::string band_;
  MaterialPoint point_;
  TwistLaw twist_;
  double c_, muzzle_x_m_, width_m_;
};

}  // namespace shotdyn
