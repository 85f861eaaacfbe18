#pragma once
// SlidingBearing: a cradle bearing fixed in G at x_b, through which the barrel slides as it
// recoils. It acts on the barrel's material point now under x_b (models/coupling/moving_station.h:
// the element under the station, the point on its deformed centreline, the force shared
// onto that element's two nodes by virtual work), so it is a SegmentedContribution
// (models/shot/contribution.h) with one segment per barrel element the point can reach —
// from a little ahead of the bearing's place at rest to `max_stroke` behind it — a pattern
// known in advance, so KLU analyses it once.
//
// The force on the point: F = −[k ramp(e − c)ⁿ − k ramp(−c)ⁿ + d step(e − c) ė] ê, e the
// offset of the deformed centreline at x_b from the bearing's centre (the barrel's stress-free
// place there), ė its rate at fixed x (the radial approach at the fixed bearing).

#include <memory>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/coupling/beam_path.h"
#include "models/loads/autodiff_load.h"
#include "models/shot/contribution.h"
#include "models/shot/load_contribution.h"

namespace shotdyn {

/// The bearing acting on one element (a, b) at the station x_b (one segment's kernel).
class BearingOnElement final : public AutoDiffLoad<BearingOnElement, 2> {
 public:
  BearingOnElement(std::string name, int node_a, int node_b, const BarrelBearingSpec& spec, const Eigen::Vector2d& centre_yz_m)
      : name_(std::move(name)), nodes_{node_a, node_b}, spec_(spec), centre_(centre_yz_m) {}
  [[nodiscard]] std::string Name() const override { return name_; }
  [[nodiscard]] std::span<const int> Nodes() const override { return nodes_; }

  template <class S>
  void Compute(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const;

 private:
  std::string name_;
  std::array<int, 2> nodes_;
  BarrelBearingSpec spec_;
  Eigen::Vector2d centre_;
};

class SlidingBearing final : public SegmentedContribution {
 public:
  /// `path`: the barrel's elements along x; `max_stroke_m`: the recoil the segments cover.
  SlidingBearing(std::string name, const BeamPath& path, const BarrelBearingSpec& spec, const Eigen::Vector2d& centre_yz_m,
                 double max_stroke_m, double ahead_m);
  [[nodiscard]] std::string Name() const override { return name_; }
  [[nodiscard]] int SegmentCount() const override { return static_cast<int>(segments_.size()); }
  void DeclareSegment(int s, Footprint& footprint) const override { segments_[static_cast<size_t>(s)]->Declare(footprint); }
  [[nodiscard]] int ActiveSegment(const EvalPoint& at) const override;
  void SegmentResidual(int s, const EvalPoint& at, std::span<double> r) const override {
    segments_[static_cast<size_t>(s)]->Residual(at, r);
  }
  void SegmentJacobian(int s, const EvalPoint& at, double cj, std::span<double> jac) const override {
    segments_[static_cast<size_t>(s)]->Jacobian(at, cj, jac);
  }
  /// The force on the barrel at state y, in G [N] (output; x is 0: the bearing is radial).
  [[nodiscard]] Vec3<double> Force_G(double t, std::span<const double> y) const;
  /// Its magnitude [N].
  [[nodiscard]] double ForceMagnitude(double t, std::span<const double> y) const { return Force_G(t, y).norm(); }
  /// The element under the bearing at state y.
  [[nodiscard]] int ElementUnder(std::span<const double> y) const;
  /// Segment s's load (the bearing on one element), e.g. for its power in the energy audit.
  [[nodiscard]] const Load& SegmentLoad(int s) const { return segments_[static_cast<size_t>(s)]->GetLoad(); }

 private:
  std::string name_;
  BeamPath path_;
  double x_m_;
  int first_ = 0, last_ = 0;
  std::vector<std::unique_ptr<LoadContribution>> segments_;
};

}  // namespace shotdyn
