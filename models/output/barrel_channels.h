#pragma once
// The barrel's support and contact channels beside the loads' in launch.csv (issue 14,
// outputs): forces that are not Loads of the shot, so LaunchParameters cannot ask a Load for
// them:
//   bearing[i].force_y_N, .force_z_N   cradle bearing i's force on the barrel, in G (a
//                                      SlidingBearing, a segmented contribution);
//   breech_pressure_force_N            the chamber pressure's axial force on the breech, x_G
//                                      (negative: rearward);
//   band.<name>.normal_force_N, .penetration_m, .friction_torque_N_m, .friction_force_N,
//   .friction_power_W                  each band against the barrel (BandBarrelContact), named
//                                      as a band in a rigid bore, so the contact onsets count
//                                      them (models/output/contact_onsets.h).
// The recoil system's force is its load's channel (recoil_force_N). Nothing without a barrel.

#include <span>
#include <string>
#include <vector>

#include "models/shot/shot_model.h"

namespace shotdyn {

/// The channel names, in the order BarrelChannelValues gives them (empty without a barrel).
[[nodiscard]] std::vector<std::string> BarrelChannelNames(const ShotModel& model);
/// Appends the channels' values at (t, y) to `out`.
void AppendBarrelChannelValues(const ShotModel& model, double t, std::span<const double> y, std::vector<double>& out);

}  // namespace shotdyn
