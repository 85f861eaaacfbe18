#pragma once
// The barrel's shape at one state, node by node (issue 14, outputs): what the recorder writes
// to snapshots/barrel_NNN.csv and what the ParaView barrel frame shows
// (models/output/vtk_snapshot.h). Per node, rear (breech) to muzzle:
//   position p_GN_G and velocity v_GN_G in G;
//   displacement_G = p_GN_G − p0_GN_G from its stress-free place (the straightness profile):
//     x the recoil's (negative rearward), y and z the deflection (droop, whip) plus any rigid
//     motion of the barrel on its bearings;
//   pitch, yaw of the node's axis x_L by the shot's conventions (pitch about z_G =
//     atan(x_y / x_x), yaw about y_G = −atan(x_z / x_x)), as the muzzle's (muzzle_motion.h);
//   outer and bore (inner) radius of the section there: of the element behind or ahead of
//     the node with the larger outer diameter (the model's sections are sampled at each
//     element's mid-span, models/barrel/barrel_mesh.h).

#include <span>
#include <string>
#include <vector>

#include "lib/math/rotation.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

struct BarrelNodeShape {
  int node = 0;             ///< index in the barrel, 0 at the breech
  double station_m = 0.0;   ///< from the barrel's rear end (material, moves with it)
  Vec3<double> p_G, v_G, displacement_G;
  double pitch_rad = 0.0, yaw_rad = 0.0;
  double outer_radius_m = 0.0, bore_radius_m = 0.0;
};

/// Every barrel node at state y; requires model.Barrel().
[[nodiscard]] std::vector<BarrelNodeShape> ComputeBarrelShape(const ShotModel& model, std::span<const double> y);

/// Column names of BarrelShapeRow (snapshots/barrel_NNN.csv), then the row of one node at time t.
[[nodiscard]] const std::vector<std::string>& BarrelShapeColumns();
[[nodiscard]] std::vector<double> BarrelShapeRow(double t, const BarrelNodeShape& n);

}  // namespace shotdyn
