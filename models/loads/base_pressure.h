#pragma once
// BasePressure: the propellant gas pressure p on a part's base, F = p A along the base's
// own axis (a follower force, paper §2), p from the built-in interior-ballistics curve or
// a table against time or travel. It stops once the base passes the muzzle.

#include <array>
#include <limits>
#include <string>

#include "lib/io/case_spec.h"
#include "models/loads/autodiff_load.h"

namespace shotdyn {

/// p(t) of the built-in curve or of a table against time [Pa] (0 for a table-vs-travel spec).
[[nodiscard]] double PressureOfTime(const PressureSpec& spec, double t_s);

class BasePressure final : public AutoDiffLoad<BasePressure, 1> {
 public:
  /// `offset_L`: the base from the node (rigid parts carry it at their CG); `base_x0_m`:
  /// the base's reference axial position (travel = x − x0); `muzzle_x_m`: +∞ without a bore.
  BasePressure(const PressureSpec& spec, int node, const Vec3<double>& offset_L, double base_x0_m, double muzzle_x_m);
  [[nodiscard]] std::string Name() const override { return "pressure on part '" + spec_.part + "'"; }
  [[nodiscard]] std::span<const int> Nodes() const override { return node_; }
  [[nodiscard]] int ChannelCount() const override { return 1; }
  [[nodiscard]] std::string ChannelName(int) const override { return "base_pressure_Pa"; }
  void Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const override;

  template <class S>
  void Compute(double t, const std::array<NodeKinematics<S>, 1>& x, std::array<NodeWrench<S>, 1>& out) const;

 private:
  template <class S>
  S Pressure(double t, const S& base_x) const;
  PressureSpec spec_;
  std::array<int, 1> node_;
  Vec3<double> offset_L_;
  double base_x0_m_, muzzle_x_m_;
};

}  // namespace shotdyn
