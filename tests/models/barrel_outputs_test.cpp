// The barrel's output channels (models/output/barrel_channels.h) and shape snapshot
// (models/output/barrel_snapshot.h) on the tank gun of cases/tank_gun_120mm.toml at rest in its
// static droop (t = 0), against statics worked out here from the case's numbers: the two
// cradle bearings carry the barrel and breech by the lever rule, the breech pressure is the
// pressure times the 120 mm bore's area, the seated bands sit at their clearances.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "lib/io/case_reader.h"
#include "models/output/barrel_channels.h"
#include "models/output/barrel_snapshot.h"
#include "models/output/launch_parameters.h"
#include "models/shot/shot_model.h"

namespace shotdyn {
namespace {

const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};

CaseSpec TankGun() {
  // The shot coarsened (its mesh does not enter the barrel's statics); the barrel as shipped.
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/tank_gun_120mm.toml", kSolvers,
                      {ParseOverride("part.penetrator.elements=20"), ParseOverride("part.sabot.elements=8")});
}

double Channel(const LaunchParameters& lp, const LaunchState& s, const std::string& name) {
  const auto& names = lp.ChannelNames();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return it == names.end() ? NAN : s.channels[static_cast<size_t>(it - names.begin())];
}

TEST(BarrelOutputs, BearingsCarryTheDroopedBarrelByTheLeverRule) {
  const CaseSpec spec = TankGun();
  const ShotModel model(spec);
  ASSERT_EQ(model.Bearings().size(), 2u);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  const LaunchParameters lp(model);
  const LaunchState s = lp.Compute(0.0, y, yp);

  // The barrel's mass: the section table integrated here (diameters linear between rows, so
  // the area is quadratic and Simpson's rule exact) plus the breech.
  const BarrelSpec& b = spec.barrel;
  double steel_kg = 0.0;
  for (size_t i = 0; i + 1 < b.section_x_m.size(); ++i) {
    const auto area = [&](double w) {
      const double d_o = b.section_outer_m[i] + w * (b.section_outer_m[i + 1] - b.section_outer_m[i]);
      const double d_i = b.section_inner_m[i] + w * (b.section_inner_m[i + 1] - b.section_inner_m[i]);
      return std::numbers::pi / 4 * (d_o * d_o - d_i * d_i);
    };
    steel_kg += b.material.density_kg_m3 * (b.section_x_m[i + 1] - b.section_x_m[i]) * (area(0) + 4 * area(0.5) + area(1)) / 6;
  }
  // The case file says ~1190 kg for the table (cases/tank_gun_120mm_barrel.csv).
  EXPECT_NEAR(steel_kg, 1190.0, 10.0);
  // The model lumps the mesh's mass (sections sampled at element mid-spans): the mid-point
  // rule on a quadratic area errs by h²/24 of its curvature, here < 1e-4 of the mass; 1e-3 is
  // far below a lost element or the breech (84 % of the total).
  double mesh_kg = 0.0, mesh_moment_kg_m = 0.0;
  for (int i = 0; i < model.Barrel()->NodeCount(); ++i) {
    const double m = model.Barrel()->nodes[static_cast<size_t>(i)].mass_kg;
    mesh_kg += m;
    mesh_moment_kg_m += m * y[static_cast<size_t>(kNodeStateSize * (model.BarrelFirstNode() + i))];
  }
  EXPECT_NEAR(mesh_kg, steel_kg + b.breech.mass_kg, 1e-3 * mesh_kg);
  std::printf("barrel steel %.6g kg from the table, mesh %.6g kg with the %.6g kg breech\n", steel_kg, mesh_kg, b.breech.mass_kg);

  // Statics of the barrel alone (the droop is solved without the shot): the bearings' upward
  // forces F_1 + F_2 = W = g Σ m and, about z at x = 0, x_1 F_1 + x_2 F_2 = g (Σ m x + m_b c_b)
  // — the breech's weight acts at its CG, c_b ahead of the rear node its mass is lumped on.
  const double g = -spec.gravity.gy;
  ASSERT_GT(g, 0.0);
  const double w = g * mesh_kg, moment = g * (mesh_moment_kg_m + b.breech.mass_kg * b.breech.cg_x_m);
  const double x1 = b.bearings[0].x_m, x2 = b.bearings[1].x_m;
  const double f2 = (moment - x1 * w) / (x2 - x1), f1 = w - f2;
  const double got1 = Channel(lp, s, "bearing[0].force_y_N"), got2 = Channel(lp, s, "bearing[1].force_y_N");
  // The droop's Newton converges to |F| ~ 1e-6 N against a weight of 2.2e4 N (measured: the sum
  // off by 2e-16 of W); the nodes' drooped x (used above) differ from their places at rest by
  // ~4e-9 m. 1e-6 of W is far above both and far below a bearing force in the wrong place
  // (the lever arms are metres: a wrong station by 1 mm moves F_2 by ~20 N, 1e-3 of W).
  EXPECT_NEAR(got1 + got2, w, 1e-6 * w);
  EXPECT_NEAR(got1, f1, 1e-6 * w);
  EXPECT_NEAR(got2, f2, 1e-6 * w);
  // No sideways load: the bearings' z forces vanish (round-off of a 1e-4 m-scale droop).
  EXPECT_NEAR(Channel(lp, s, "bearing[0].force_z_N"), 0.0, 1e-9 * w);
  EXPECT_NEAR(Channel(lp, s, "bearing[1].force_z_N"), 0.0, 1e-9 * w);
  std::printf("bearing forces at t = 0: %.12g N and %.12g N (lever rule %.12g, %.12g); weight %.12g N, sum off by %.3g of it\n",
              got1, got2, f1, f2, w, (got1 + got2 - w) / w);

  // The breech pressure: −p π (0.060 m)² along the breech's axis (x_G to 1 − 5e-9: the droop
  // slope at the breech is ~1e-4 rad), p the shot's base pressure at t = 0 (its channel).
  const double p = Channel(lp, s, "base_pressure_Pa");
  EXPECT_GT(p, 0.0);
  EXPECT_NEAR(Channel(lp, s, "breech_pressure_force_N"), -p * std::numbers::pi * 0.060 * 0.060, 1e-7 * p * 0.0113);

  // The bands bear on the barrel (no rigid-bore band loads), named as bands. The seated shot
  // is translated, not turned, so that the seated driving band (clearance −50 µm, at x = 0.28 m)
  // is centred in the drooped bore: its offset beyond the clearance is 50 µm (plus the law's
  // smoothing of |Δ| at the centre, ~1e-11 m). The straight shot's front band (+200 µm, at
  // x = 0.56 m) then sits off the bore's centre by the droop's rise between the two: the
  // barrel's centreline y there, read here from its nodes by linear interpolation (the
  // centreline's cubic departs from the chord by h |Δslope| / 8: 0.09 m × ~3e-6 / 8 ≈ 4e-8 m
  // here; 1e-7 m allows it, and is 1/24 of the 2.4 µm rise itself).
  const auto centre_y = [&](double x) {
    const int first = model.BarrelFirstNode();
    for (int i = 0; i + 1 < model.Barrel()->NodeCount(); ++i) {
      const double xa = y[static_cast<size_t>(kNodeStateSize * (first + i))];
      const double xb = y[static_cast<size_t>(kNodeStateSize * (first + i + 1))];
      if (x >= xa && x <= xb) {
        const double ya = y[static_cast<size_t>(kNodeStateSize * (first + i) + 1)];
        const double yb = y[static_cast<size_t>(kNodeStateSize * (first + i + 1) + 1)];
        return ya + (x - xa) / (xb - xa) * (yb - ya);
      }
    }
    ADD_FAILURE() << "x = " << x << " not on the barrel";
    return std::nan("");
  };
  const double rise_m = std::abs(centre_y(0.56) - centre_y(0.28));
  std::printf("front band off the drooped bore's centre by %.4g m; driving band offset beyond clearance %.12g m, front %.12g m\n",
              rise_m, Channel(lp, s, "band.driving.penetration_m"), Channel(lp, s, "band.front.penetration_m"));
  EXPECT_NEAR(Channel(lp, s, "band.driving.penetration_m"), 5.0e-5, 1e-9);
  EXPECT_NEAR(Channel(lp, s, "band.front.penetration_m"), -2.0e-4 + rise_m, 1e-7);
  EXPECT_GT(Channel(lp, s, "band.driving.normal_force_N"), 0.0);
  EXPECT_LT(std::abs(Channel(lp, s, "band.front.normal_force_N")), 1e-6);
}

TEST(BarrelOutputs, ShapeSnapshotIsTheDroopFromTheStressFreePlace) {
  const CaseSpec spec = TankGun();
  const ShotModel model(spec);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  const std::vector<BarrelNodeShape> shape = ComputeBarrelShape(model, y);
  ASSERT_EQ(static_cast<int>(shape.size()), model.Barrel()->NodeCount());
  // Breech to muzzle, 5.28 m of stations; the muzzle's displacement is the muzzle motion's.
  EXPECT_EQ(shape.front().station_m, 0.0);
  EXPECT_NEAR(shape.back().station_m, 5.28, 1e-12);
  const LaunchParameters lp(model);
  const LaunchState s = lp.Compute(0.0, y, yp);
  EXPECT_EQ(shape.back().displacement_G(1), s.barrel[0]);  // muzzle_y_m: the stress-free muzzle is on the axis
  EXPECT_EQ(shape.back().pitch_rad, s.barrel[4]);
  EXPECT_LT(shape.back().displacement_G(1), 0.0);  // drooped
  // Sections from the table (cases/tank_gun_120mm_barrel.csv): the 160 mm chamber at the
  // breech, the 120 mm bore and a 160 mm outer diameter (less the last element's taper:
  // 0.04 m over 2.48 m, half an element of ~0.09 m) at the muzzle.
  EXPECT_NEAR(shape.front().bore_radius_m, 0.080, 1e-12);
  EXPECT_NEAR(shape.back().bore_radius_m, 0.060, 1e-12);
  EXPECT_NEAR(shape.back().outer_radius_m, 0.080, 0.5 * 0.04 / 2.48 * 0.1);
}

}  // namespace
}  // namespace shotdyn
