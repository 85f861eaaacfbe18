#pragma once
// RiflingBarrelCoupling: the engraved band's rifling (models/loads/rifling_coupling.h) with a
// flexible, recoiling [barrel]: the grooves are cut in the barrel, so the coupling ties the
// shot's spin to its travel RELATIVE to the barrel element under the band, and its reaction
// acts on that element (Newton's third law; issue 14). With the band centre c on the shot,
// the station r(ξ) of the barrel under it (models/coupling/moving_station.h) and the wall's
// material velocity at c, v_w = ṙ|_ξ + ω_w × (c − r),
//
//   slip  s = (ω_x − ω_w,x) − k(s_b) (v_c,x − v_w,x),   torque  T = −(J/τ) s · fade,
//   on the shot: the couple T x_G and the force −T k x_G at c (as RiflingCoupling's),
//   on the barrel: −(that force) at c and −(that couple), i.e. at r with the extra couple
//   (c − r) × (−f), shared onto the element by virtual work,
//
// with k the twist rate at the band's station s_b in the barrel's reference x (the grooves
// move with the barrel) and the fade past the barrel's current muzzle. The pair's power is
// T (ω_x − ω_w,x) − T k (v_c,x − v_w,x) = T s = −(J/τ) s² fade ≤ 0: it only dissipates, and
// the barrel's roll reaction about x_G is exactly −T. Without a barrel it reduces to
// RiflingCoupling (ω_w = v_w = 0).
//
// Segments: as BandBarrelContact's, one per barrel element the band can reach, each on 4 nodes
// (shot a, shot b, barrel a, barrel b), exact Jacobian by forward AD (SegmentedWrench).

#include <array>
#include <string>

#include "models/contact/rifling.h"
#include "models/coupling/beam_path.h"
#include "models/coupling/segmented_wrench.h"
#include "models/loads/material_point.h"

namespace shotdyn {

class RiflingBarrelCoupling final : public SegmentedWrench<RiflingBarrelCoupling, 4> {
 public:
  /// `point` the band's point on the shot; `twist` with stations in the barrel's reference x;
  /// `coefficient_n_m_s` J/τ; `width_m` the band's width (the fade length is width / 8);
  /// `elements` as for BandBarrelContact. Throws std::invalid_argument for a bad range.
  RiflingBarrelCoupling(std::string band, const MaterialPoint& point, TwistLaw twist, double coefficient_n_m_s,
                        double width_m, BeamPath barrel, std::array<int, 2> elements = {0, -1});

  [[nodiscard]] std::string Name() const override { return "rifling at band '" + band_ + "' on the barrel"; }
  [[nodiscard]] int SegmentCount() const override { return last_ - first_ + 1; }
  [[nodiscard]] std::array<int, 4> SegmentNodes(int s) const;
  [[nodiscard]] int ActiveSegment(const EvalPoint& at) const override;
  [[nodiscard]] const BeamPath& Barrel() const { return barrel_; }

  /// The grooves' torque T about x_G on the shot at (t, y) [N m] (0 when it acts on nothing).
  [[nodiscard]] double Torque(double t, std::span<const double> y) const;

  template <class S>
  void Compute(int s, double t, const std::array<NodeKinematics<S>, 4>& x, std::array<NodeWrench<S>, 4>& out) const;

 private:
  template <class S>
  S Evaluate(int s, const std::array<NodeKinematics<S>, 4>& x, std::array<NodeWrench<S>, 4>& out) const;

  std::string band_;
  MaterialPoint point_;
  TwistLaw twist_;
  double c_, fade_m_;
  BeamPath barrel_;
  int first_, last_;
};

}  // namespace shotdyn
