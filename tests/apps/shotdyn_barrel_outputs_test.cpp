// The barrel's outputs through the real program (issue 14, outputs): a coarse tank-gun run
// (cases/tank_gun_120mm.toml) writes the supports' and bands' channels to launch.csv, the
// barrel's shape snapshots, the bands' contact onsets in summary.json, and `shotdyn plot`
// draws the muzzle, recoil, support and barrel-shape figures (a barrel-less run draws none:
// shotdyn_workflow_test.cpp, Plot.RunFiguresAppear). The recoil force is checked against the
// spring–damper law the test sets, at the stroke and velocity launch.csv records; the breech
// force against the base pressure times the 120 mm bore's area.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

/// Columns of a CSV written by shotdyn (a header line, then numbers).
std::map<std::string, std::vector<double>> ReadColumns(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    size_t k = 0;
    for (std::string v; std::getline(r, v, ',') && k < names.size(); ++k) cols[names[k]].push_back(std::strtod(v.c_str(), nullptr));  // (stod throws on subnormals)
  }
  return cols;
}

// The recoil system as the test sets it (the shipped case's values, stated here).
constexpr double kPreload = 2.0e4, kStiffness = 2.0e5, kDamping = 4.0e4;

const std::string kTankGun = std::string(SHOTDYN_SOURCE_DIR) + "/cases/tank_gun_120mm.toml" +
                             " --set part.penetrator.elements=20 --set part.sabot.elements=8 --set barrel.elements=30" +
                             " --set solver.rtol=1e-5 --set 'output.snapshot_times=[0.0, 2.0e-3, 4.0e-3]'" +
                             " --set barrel.recoil.preload=2.0e4 --set barrel.recoil.stiffness=2.0e5" +
                             " --set barrel.recoil.damping=4.0e4";

TEST(BarrelOutputs, TankGunRunWritesSupportChannelsShapesAndFigures) {
  const fs::path out = AbsentDir("barrel-outputs");
  const ProgramResult run = RunProgram("run " + kTankGun + " -q -o " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto c = ReadColumns(out / "launch.csv");
  for (const char* name : {"bearing[0].force_y_N", "bearing[0].force_z_N", "bearing[1].force_y_N", "bearing[1].force_z_N",
                           "recoil_force_N", "breech_pressure_force_N", "band.driving.normal_force_N",
                           "band.front.penetration_m", "recoil_stroke_m", "recoil_velocity_m_s", "base_pressure_Pa"})
    ASSERT_TRUE(c.count(name)) << name;
  const auto& t = c["t"];
  size_t recoiling = 0, pressed = 0;
  double worst_recoil = 0.0, worst_breech = 0.0;
  const double muzzle_x = 4.68, bore_area = std::numbers::pi * 0.060 * 0.060;
  for (size_t i = 0; i < t.size(); ++i) {
    const double s = c["recoil_stroke_m"][i], s_dot = c["recoil_velocity_m_s"][i], f = c["recoil_force_N"][i];
    if (s > 1e-3) {  // the preload's smoothed switch (10 µm wide) is 1 to round-off past 100 widths
      ++recoiling;
      worst_recoil = std::max(worst_recoil, std::abs(f - (kPreload + kStiffness * s + kDamping * s_dot)) / std::abs(f));
    }
    // The pressure acts on the sabot's base, 0.25 m ahead of the shot's rearmost base (base_x_m);
    // its 1 mm fade at the muzzle is then e⁻⁵⁰ away.
    if (c["base_x_m"][i] < muzzle_x - 0.25 - 0.05) {
      ++pressed;
      const double p = c["base_pressure_Pa"][i];
      worst_breech = std::max(worst_breech, std::abs(c["breech_pressure_force_N"][i] + p * bore_area) / (p * bore_area));
    }
  }
  std::printf("rows %zu: recoiling %zu, worst recoil-law error %.3g; in bore %zu, worst breech-force error %.3g\n",
              t.size(), recoiling, worst_recoil, pressed, worst_breech);
  EXPECT_GT(recoiling, 20u);
  EXPECT_GT(pressed, 100u);
  // Both sides from the same doubles, written and read back at full precision: round-off.
  EXPECT_LT(worst_recoil, 1e-12);
  // The force acts along the breech's axis, tilted by the barrel's slope there (< 1e-3 rad):
  // cos θ = 1 − 5e-7 at most.
  EXPECT_LT(worst_breech, 1e-6);

  // The bearings hold the barrel up throughout (together at least the breech's weight at t = 0,
  // 1000 kg × 9.81; lever rule checked in models_tests BarrelOutputs).
  EXPECT_GT(c["bearing[0].force_y_N"][0] + c["bearing[1].force_y_N"][0], 9.81e3);

  // The bands on the barrel count their contact onsets as in a rigid bore.
  const auto doc = ReadJson(out / "summary.json");
  const auto& onsets = doc["launch"]["band_contact_onsets"];
  ASSERT_TRUE(onsets.contains("driving") && onsets.contains("front")) << onsets.dump();
  std::printf("onsets: driving %d, front %d\n", onsets["driving"]["count"].get<int>(), onsets["front"]["count"].get<int>());
  ASSERT_TRUE(doc["launch"]["at_exit"].contains("barrel"));

  // Barrel shape snapshots beside the shot's, one per snapshot time.
  for (const char* f : {"barrel_000.csv", "barrel_001.csv", "barrel_002.csv"}) EXPECT_TRUE(fs::exists(out / "snapshots" / f)) << f;
  auto b = ReadColumns(out / "snapshots" / "barrel_000.csv");
  EXPECT_EQ(b["node"].size(), 31u);  // 30 elements
  EXPECT_LT(b["dy_m"].back(), 0.0);  // the drooped muzzle at t = 0

  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib (python3-matplotlib)";
  const ProgramResult plot = RunProgram("plot " + out.string());
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  for (const char* png : {"muzzle.png", "recoil.png", "support_forces.png", "barrel_shapes.png", "band_forces.png",
                          "deformed_shape.png"})
    EXPECT_GT(fs::exists(out / "plots" / png) ? fs::file_size(out / "plots" / png) : 0u, 1000u) << png << "\n" << plot.output;
}

}  // namespace
}  // namespace shotdyn
