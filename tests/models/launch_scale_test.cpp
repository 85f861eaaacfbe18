// LaunchParameterScale (models/output/launch_scale.h): each launch parameter is judged
// against the size of its kind of motion, so a near-zero member of a pair is not.

#include <gtest/gtest.h>

#include "models/output/launch_scale.h"

namespace shotdyn {
namespace {

TEST(LaunchScale, PairsShareTheLargerMagnitudeAndAxialQuantitiesTheirOwn) {
  const std::map<std::string, double> v = {
      {"pitch_rate_rad_s", -0.44}, {"yaw_rate_rad_s", 0.002},        {"spin_rate_rad_s", 0.018},
      {"bounce_velocity_y_m_s", -0.04}, {"bounce_velocity_z_m_s", -0.01}, {"t_s", 0.005},
      {"axial_velocity_m_s", 1500.0},   {"axial_acceleration_m_s2", 1e-9}, {"bend_m", 1e-4},
      {"bend_by_part_m.rod", 2e-4},     {"max_bend_in_bore_m", 3e-4}};
  EXPECT_DOUBLE_EQ(LaunchParameterScale("yaw_rate_rad_s", v).value, 0.44);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("pitch_rate_rad_s", v).value, 0.44);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("spin_rate_rad_s", v).value, 0.44) << "a smooth-bore spin: the transverse rates";
  EXPECT_DOUBLE_EQ(LaunchParameterScale("bounce_velocity_z_m_s", v).value, 0.04);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("axial_acceleration_m_s2", v).value, 1500.0 / 0.005);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("bend_m", v).value, 3e-4);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("axial_velocity_m_s", v).value, 1500.0);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("pitch_rad", v).value, 0.0) << "absent quantities count as 0";
  EXPECT_FALSE(LaunchParameterScale("yaw_rate_rad_s", v).basis.empty());
}

TEST(LaunchScale, TheMuzzlesMotionIsJudgedByPairsAsTheShots) {
  // A gun that droops in y: muzzle z and its yaw are near zero, the y ones are not.
  const std::map<std::string, double> v = {
      {"barrel.muzzle_y_m", -1.5e-3},           {"barrel.muzzle_z_m", 1.3e-5},
      {"barrel.muzzle_velocity_y_m_s", 0.05},   {"barrel.muzzle_velocity_z_m_s", -0.03},
      {"barrel.muzzle_pitch_rad", -5.8e-4},     {"barrel.muzzle_yaw_rad", 1.8e-5},
      {"barrel.muzzle_pitch_rate_rad_s", 0.02}, {"barrel.muzzle_yaw_rate_rad_s", 0.1},
      {"barrel.recoil_stroke_m", 0.016}};
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.muzzle_z_m", v).value, 1.5e-3);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.muzzle_y_m", v).value, 1.5e-3);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.muzzle_velocity_z_m_s", v).value, 0.05);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.muzzle_yaw_rad", v).value, 5.8e-4);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.muzzle_pitch_rate_rad_s", v).value, 0.1);
  EXPECT_DOUBLE_EQ(LaunchParameterScale("barrel.recoil_stroke_m", v).value, 0.016) << "its own magnitude";
  EXPECT_EQ(LaunchParameterScale("barrel.muzzle_z_m", v).basis, "max(|muzzle y|, |muzzle z|)");
}

}  // namespace
}  // namespace shotdyn
