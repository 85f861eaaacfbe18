#pragma once
// Launch parameters by the paper's section 4 definitions, from one state of a shot:
//   bounce            the mass-weighted centre of gravity (y, z) of the deformed shot;
//   bounce velocity   total linear momentum / total mass;
//   pitch, yaw        the angle of the straight-line least-squares fit of the nodal
//                     positions: pitch about z_G (x towards +y) = atan(dy/dx), yaw about
//                     y_G (x towards −z) = −atan(dz/dx);
//   pitch/yaw rates   the paper's: total angular momentum about the CG, z_G and y_G
//                     components, over the shot's inertia about that axis through the CG.
//                     For a spinning shot these are not the rates of its axis: a rigid
//                     symmetric body with spin p tilted by (θ, ψ) has, to first order,
//                     H_z/I_zz = θ̇ − (I_a/I_t) p ψ and H_y/I_yy = ψ̇ + (I_a/I_t) p θ
//                     (docs/firing.md §8);
//   pitch/yaw axis rates  θ̇, ψ̇: the time derivatives of the fitted line's pitch and yaw,
//                     from the fit's derivative with the points' velocities;
// plus spin rate (H_x / I_xx), travel and axial velocity and acceleration of the CG, and
// the bend: the largest distance of a node from the fitted line (whole shot and per part).
// A rigid part contributes the stations of its equivalent flexible mesh to the line fit.

#include <span>
#include <string>
#include <vector>

#include "models/shot/shot_model.h"

namespace shotdyn {

struct LaunchState {
  double t_s = 0.0;
  double travel_m = 0.0;              ///< CG axial displacement from its start
  double axial_velocity_m_s = 0.0;
  double axial_acceleration_m_s2 = 0.0;
  double bounce_y_m = 0.0, bounce_z_m = 0.0;
  double bounce_velocity_y_m_s = 0.0, bounce_velocity_z_m_s = 0.0;
  double pitch_rad = 0.0, yaw_rad = 0.0;
  double pitch_rate_rad_s = 0.0, yaw_rate_rad_s = 0.0;            ///< H_z / I_zz, H_y / I_yy (paper §4)
  double pitch_axis_rate_rad_s = 0.0, yaw_axis_rate_rad_s = 0.0;  ///< dθ/dt, dψ/dt of the fitted line
  double spin_rate_rad_s = 0.0;
  double bend_m = 0.0;
  std::vector<double> part_bend_m;   ///< per part, each against its own fitted line
  double base_x_m = 0.0;             ///< rearmost base of the shot (node 0 of each part) in G
  /// The loads' channels (band forces, pressure…), in model order, then with a [barrel] its
  /// supports' and bands' (models/output/barrel_channels.h).
  std::vector<double> channels;
  /// With a [barrel]: the muzzle's motion and the recoil (models/barrel/muzzle_motion.h), in
  /// MuzzleMotionColumns() order; empty without one.
  std::vector<double> barrel;
};

class LaunchParameters {
 public:
  explicit LaunchParameters(const ShotModel& model);
  /// Names of the scalar columns, in the order Values() gives them.
  [[nodiscard]] std::vector<std::string> Columns() const;
  [[nodiscard]] LaunchState Compute(double t, std::span<const double> y, std::span<const double> yp) const;
  [[nodiscard]] std::vector<double> Values(const LaunchState& s) const;
  /// Names of the channels, in the order of LaunchState::channels.
  [[nodiscard]] const std::vector<std::string>& ChannelNames() const { return channel_names_; }
  /// a + f (b − a), every value (time included).
  [[nodiscard]] LaunchState Interpolate(const LaunchState& a, const LaunchState& b, double f) const;

 private:
  const ShotModel& model_;
  double cg0_x_m_ = 0.0;
  std::vector<std::string> channel_names_;
};

}  // namespace shotdyn
