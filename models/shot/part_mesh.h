#pragma once
// The finite-element mesh of one shot part: nodes with lumped mass and
// principal inertias, and beam elements, all on the stress-free reference
// geometry (which may be bowed). Built once from a PartSpec; immutable.

#include <span>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "lib/math/rotation.h"
#include "models/beam/beam_element.h"

namespace shotdyn {

struct MeshNode {
  double station_m = 0.0;        ///< arc position along the reference axis from the part's rear end
  Vec3<double> p0_GN_G;          ///< reference (stress-free) position in G
  Quat<double> q0_GL;            ///< reference orientation of the node's principal axes (x_L on the tangent)
  double mass_kg = 0.0;          ///< lumped: half of each adjacent element's mass
  Vec3<double> inertia_L_kg_m2;  ///< principal moments (I_xx polar, I_yy, I_zz) from the tributary length
};

struct PartMesh {
  std::string name;
  double length_m = 0.0;
  std::vector<MeshNode> nodes;            ///< N + 1, rear to front
  std::vector<BeamElementData> elements;  ///< N; element e joins nodes e and e + 1
  std::vector<TubeSection> element_sections;
  DampingSpec damping;
  /// A rigid part has one node at its centre of gravity carrying the whole part's mass
  /// and inertias; `shape_points_L` are the stations of the equivalent flexible mesh
  /// relative to that node, in its axes (for the launch parameters' line fit).
  bool rigid = false;
  std::vector<Vec3<double>> shape_points_L;

  [[nodiscard]] int NodeCount() const { return static_cast<int>(nodes.size()); }
  [[nodiscard]] int ElementCount() const { return static_cast<int>(elements.size()); }
  /// Index of the node nearest the station (m from the rear end).
  [[nodiscard]] int NearestNode(double station_m) const;
  [[nodiscard]] double TotalMass_kg() const;
};

/// Stations closer than this fraction of the part's length are one node.
inline constexpr double kStationMergeFraction = 1e-9;

/// The part's stations that must be nodes: its section changes and `required_m` (where a
/// pin, a spin drive, a point force or an interface end acts; docs/theory.md "Loads between
/// nodes"). The intervals between them share the part's elements in proportion to their
/// length (at least one each) and are meshed uniformly, so every such station is a node.
[[nodiscard]] PartMesh BuildPartMesh(const PartSpec& spec, std::span<const double> required_m = {});

/// The rigid body with the mass, centre of gravity and inertias of one or more flexible
/// meshes (parallel-axis sums over their lumped nodes), its axes those of the bore
/// (x_L = x_G). Its node's station is the CG's distance from the rearmost base.
[[nodiscard]] PartMesh CollapseToRigid(std::span<const PartMesh> flexible, const std::string& name);

/// Stress-free bow offset (y, z) at a station along a part of the given length.
[[nodiscard]] Eigen::Vector2d BowOffset(const BowSpec& bow, double length_m, double station_m);

}  // namespace shotdyn
