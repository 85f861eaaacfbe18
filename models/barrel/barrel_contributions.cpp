#include "models/barrel/barrel_contributions.h"

#include <algorithm>
#include <string>

#include "models/barrel/barrel_loads.h"
#include "models/barrel/barrel_mesh.h"
#include "models/barrel/sliding_bearing.h"
#include "models/loads/nodal_force.h"
#include "models/shot/beam_contribution.h"
#include "models/shot/constant_force_contribution.h"
#include "models/shot/load_contribution.h"
#include "models/shot/node_inertia.h"

namespace shotdyn {

BeamPath BarrelPath(const PartMesh& mesh, int first_node) {
  std::vector<std::array<int, 2>> elements;
  std::vector<std::array<double, 2>> x;
  for (int e = 0; e < mesh.ElementCount(); ++e) {
    elements.push_back({first_node + e, first_node + e + 1});
    x.push_back({mesh.nodes[static_cast<size_t>(e)].p0_GN_G(0), mesh.nodes[static_cast<size_t>(e) + 1].p0_GN_G(0)});
  }
  return BeamPath(std::move(elements), std::move(x));
}

double BarrelRollStiffness(const BarrelSpec& spec, const PartMesh& mesh) {
  if (spec.recoil.roll_stiffness_n_m_rad > 0.0) return spec.recoil.roll_stiffness_n_m_rad;
  return 100.0 * mesh.elements.front().stiffness.gj_n_m2 / mesh.length_m;
}

void AddBarrelContributions(const BarrelSpec& spec, const PartMesh& mesh, const GravitySpec& gravity,
                            const BarrelContributionOptions& o, std::vector<std::unique_ptr<Contribution>>& out,
                            BarrelContributionViews* views) {
  // Moves a load into a contribution, listing it in `views` first.
  auto add_load = [&](std::unique_ptr<Load> load) {
    if (views != nullptr) views->loads.push_back(load.get());
    out.push_back(std::make_unique<LoadContribution>(std::move(load)));
  };
  const int n0 = o.first_node;
  for (int i = 0; i < mesh.NodeCount(); ++i) {
    const MeshNode& n = mesh.nodes[static_cast<size_t>(i)];
    out.push_back(std::make_unique<NodeInertia>(NodeInertiaData{n0 + i, n.mass_kg, n.inertia_L_kg_m2,
                                                                mesh.damping.nodal_linear_per_s,
                                                                mesh.damping.nodal_angular_per_s, o.gyro_factor}));
  }
  const bool damped = mesh.damping.stiffness_proportional_s > 0.0;
  for (int e = 0; e < mesh.ElementCount(); ++e)
    out.push_back(std::make_unique<BeamContribution>("beam element barrel[" + std::to_string(e) + "]",
                                                     mesh.elements[static_cast<size_t>(e)], n0 + e, n0 + e + 1, damped, damped));
  const Vec3<double> g(gravity.gx, gravity.gy, gravity.gz);
  if (g.squaredNorm() > 0.0)
    for (int i = 0; i < mesh.NodeCount(); ++i) {
      // The breech's weight acts at its CG, off the rear node: the moment d × m_b g about
      // the node, fixed in G (the breech turns by the droop's slope only, ~1e-4 rad).
      const BreechSpec& b = spec.breech;
      const Vec3<double> m_G = i == 0 ? Vec3<double>(Vec3<double>(b.cg_x_m, b.cg_y_m, b.cg_z_m).cross(b.mass_kg * g))
                                      : Vec3<double>::Zero();
      auto weight = std::make_unique<ConstantNodalForce>("gravity at barrel.node[" + std::to_string(i) + "]", n0 + i,
                                                         mesh.nodes[static_cast<size_t>(i)].mass_kg * g, m_G);
      const ConstantNodalForce* viewed = weight.get();
      if (views != nullptr) views->loads.push_back(viewed);
      out.push_back(LoadAsContribution(std::move(weight), viewed));
    }
  const BeamPath path = BarrelPath(mesh, n0);
  // Segments from a little ahead of each bearing (the barrel's forward give, and its droop's
  // stretch) to max_stroke behind it: 2 % of the barrel's length plus one element.
  const double ahead = 0.02 * mesh.length_m + mesh.length_m / mesh.ElementCount();
  for (size_t b = 0; b < spec.bearings.size(); ++b) {
    const BarrelBearingSpec& bs = spec.bearings[b];
    const Eigen::Vector2d centre = BowOffset(BarrelBow(spec), mesh.length_m, bs.x_m - spec.rear_x_m);
    auto bearing = std::make_unique<SlidingBearing>("bearing[" + std::to_string(b) + "]", path, bs, centre,
                                                    spec.recoil.max_stroke_m, ahead);
    if (views != nullptr) views->bearings.push_back(bearing.get());
    out.push_back(std::move(bearing));
  }
  const MeshNode& rear = mesh.nodes.front();
  add_load(std::make_unique<RecoilSystem>(n0, spec.recoil, rear.p0_GN_G(0), rear.q0_GL, BarrelRollStiffness(spec, mesh),
                                          o.latch_stiffness_n_m));
}

}  // namespace shotdyn
