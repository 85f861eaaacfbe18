#include "models/output/vtk_snapshot.h"

#include <algorithm>

#include "models/output/barrel_snapshot.h"
#include "models/shot/diagnostics.h"

namespace shotdyn {
namespace {

/// Outer radius at node i of a flexible part: the larger of its neighbouring elements'.
double NodeSectionRadius_m(const PartMesh& part, int i) {
  if (part.element_sections.empty()) return 0.0;
  const int last = static_cast<int>(part.element_sections.size()) - 1;
  const auto& before = part.element_sections[static_cast<size_t>(std::clamp(i - 1, 0, last))];
  const auto& after = part.element_sections[static_cast<size_t>(std::clamp(i, 0, last))];
  return 0.5 * std::max(before.outer_diameter_m, after.outer_diameter_m);
}

void Append(VtkPointArray& a, const Vec3<double>& v) { a.values.insert(a.values.end(), {v(0), v(1), v(2)}); }

}  // namespace

VtkPolylineGrid ShotGrid(const ShotModel& model, double t, std::span<const double> y, const Mat3<double>& R_GS) {
  VtkPolylineGrid grid;
  VtkPointArray d_G{"displacement_G_m", 3, false, {}}, d_S{"displacement_S_m", 3, false, {}};
  VtkPointArray v_G{"velocity_G_m_s", 3, false, {}}, spin{"spin_rate_rad_s", 1, false, {}};
  VtkPointArray radius{"section_radius_m", 1, false, {}}, part_id{"part_id", 1, true, {}};
  VtkPointArray node{"node", 1, true, {}}, station{"station_m", 1, false, {}};
  const Bore* bore = model.GetBore().get();
  for (size_t p = 0; p < model.Parts().size(); ++p) {
    const PartMesh& part = model.Parts()[p];
    std::vector<int> cell;
    for (int i = 0; i < part.NodeCount(); ++i) {
      const int g = model.GlobalNode(static_cast<int>(p), i);
      const Vec3<double> p_GN_G = NodePosition(y, g);
      Vec3<double> d_G_m(0.0, p_GN_G(1), p_GN_G(2));
      if (bore != nullptr) d_G_m.tail<2>() -= bore->Centreline(t, p_GN_G(0)).centre_m;
      cell.push_back(static_cast<int>(grid.points.size()));
      grid.points.push_back({p_GN_G(0), p_GN_G(1), p_GN_G(2)});
      Append(d_G, d_G_m);
      Append(d_S, R_GS.transpose() * d_G_m);
      Append(v_G, NodeVelocity(y, g));
      spin.values.push_back(NodeSpinRate(y, g));
      radius.values.push_back(part.rigid ? 0.0 : NodeSectionRadius_m(part, i));
      part_id.values.push_back(static_cast<double>(p));
      node.values.push_back(i);
      station.values.push_back(part.nodes[static_cast<size_t>(i)].station_m);
    }
    grid.cells.push_back(std::move(cell));
  }
  grid.point_data = {std::move(d_G), std::move(d_S), std::move(v_G), std::move(spin),
                     std::move(radius), std::move(part_id), std::move(node), std::move(station)};
  return grid;
}

VtkPolylineGrid BoreGrid(const Bore& bore, double t) {
  VtkPolylineGrid grid;
  VtkPointArray radius{"section_radius_m", 1, false, {}};
  std::vector<int> cell;
  for (double x : bore.StraightBetween_m()) {
    const Eigen::Vector2d c = bore.Centreline(t, x).centre_m;
    cell.push_back(static_cast<int>(grid.points.size()));
    grid.points.push_back({x, c(0), c(1)});
    radius.values.push_back(bore.Radius_m());
  }
  grid.cells.push_back(std::move(cell));
  grid.point_data.push_back(std::move(radius));
  return grid;
}

VtkPolylineGrid BarrelGrid(const ShotModel& model, std::span<const double> y) {
  VtkPolylineGrid grid;
  VtkPointArray d_G{"displacement_G_m", 3, false, {}}, v_G{"velocity_G_m_s", 3, false, {}};
  VtkPointArray radius{"section_radius_m", 1, false, {}}, bore_radius{"bore_radius_m", 1, false, {}};
  VtkPointArray node{"node", 1, true, {}}, station{"station_m", 1, false, {}};
  std::vector<int> cell;
  for (const BarrelNodeShape& n : ComputeBarrelShape(model, y)) {
    cell.push_back(static_cast<int>(grid.points.size()));
    grid.points.push_back({n.p_G(0), n.p_G(1), n.p_G(2)});
    Append(d_G, n.displacement_G);
    Append(v_G, n.v_G);
    radius.values.push_back(n.outer_radius_m);
    bore_radius.values.push_back(n.bore_radius_m);
    node.values.push_back(n.node);
    station.values.push_back(n.station_m);
  }
  grid.cells.push_back(std::move(cell));
  grid.point_data = {std::move(d_G), std::move(v_G), std::move(radius), std::move(bore_radius), std::move(node),
                     std::move(station)};
  return grid;
}

}  // namespace shotdyn
