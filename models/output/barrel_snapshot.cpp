#include "models/output/barrel_snapshot.h"

#include <algorithm>
#include <cmath>

#include "models/shot/diagnostics.h"

namespace shotdyn {

std::vector<BarrelNodeShape> ComputeBarrelShape(const ShotModel& model, std::span<const double> y) {
  const PartMesh& barrel = *model.Barrel();
  const int first = model.BarrelFirstNode();
  const int last_element = barrel.ElementCount() - 1;
  std::vector<BarrelNodeShape> out;
  for (int i = 0; i < barrel.NodeCount(); ++i) {
    const MeshNode& mn = barrel.nodes[static_cast<size_t>(i)];
    BarrelNodeShape n;
    n.node = i;
    n.station_m = mn.station_m;
    n.p_G = NodePosition(y, first + i);
    n.v_G = NodeVelocity(y, first + i);
    n.displacement_G = n.p_G - mn.p0_GN_G;
    const Vec3<double> x = QuatToMatrix<double>(QuatNormalized<double>(NodeOrientation(y, first + i))).col(0);
    n.pitch_rad = std::atan2(x(1), x(0));
    n.yaw_rad = -std::atan2(x(2), x(0));
    const TubeSection& behind = barrel.element_sections[static_cast<size_t>(std::clamp(i - 1, 0, last_element))];
    const TubeSection& ahead = barrel.element_sections[static_cast<size_t>(std::clamp(i, 0, last_element))];
    const TubeSection& s = behind.outer_diameter_m >= ahead.outer_diameter_m ? behind : ahead;
    n.outer_radius_m = 0.5 * s.outer_diameter_m;
    n.bore_radius_m = 0.5 * s.inner_diameter_m;
    out.push_back(n);
  }
  return out;
}

const std::vector<std::string>& BarrelShapeColumns() {
  static const std::vector<std::string> kColumns = {
      "t",      "node",   "station_m", "x_m",          "y_m",       "z_m",     "dx_m",           "dy_m",
      "dz_m",   "vx_m_s", "vy_m_s",    "vz_m_s",       "pitch_rad", "yaw_rad", "outer_radius_m", "bore_radius_m"};
  return kColumns;
}

std::vector<double> BarrelShapeRow(double t, const BarrelNodeShape& n) {
  return {t,
          static_cast<double>(n.node),
          n.station_m,
          n.p_G(0),
          n.p_G(1),
          n.p_G(2),
          n.displacement_G(0),
          n.displacement_G(1),
          n.displacement_G(2),
          n.v_G(0),
          n.v_G(1),
          n.v_G(2),
          n.pitch_rad,
          n.yaw_rad,
          n.outer_radius_m,
          n.bore_radius_m};
}

}  // namespace shotdyn
