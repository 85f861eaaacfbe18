#include "models/shot/shot_mesh.h"

#include <algorithm>
#include <stdexcept>

#include "models/barrel/barrel_mesh.h"

namespace shotdyn {
namespace {

/// The stations of part `part` that must be nodes (BuildPartMesh): where a pin, a spin
/// drive or a point force is given by x, and where an interface's range ends on the inner
/// part. Loads between nodes (bands, rifling) need none: they act through the element under
/// them (models/loads/material_point.h). Outputs (history nodes, the spin reference) take
/// the nearest node and never change the mesh.
std::vector<double> RequiredStations(const CaseSpec& spec, const PartSpec& part) {
  std::vector<double> out;
  auto add = [&](const NodeRef& r) {
    const bool mine = r.part == part.name || (r.part.empty() && &part == &spec.parts.front());
    if (mine && r.x_m) out.push_back(*r.x_m);
  };
  for (const PinSpec& p : spec.pins) add(p.at);
  for (const SpinDriveSpec& d : spec.drives) add(d.at);
  for (const NodalForceSpec& f : spec.forces) add(f.at);
  for (const InterfaceSpec& i : spec.interfaces) {
    if (i.inner != part.name) continue;
    double from = i.from_x_m, to = i.to_x_m;
    if (!(to > from)) {  // not given: the parts' overlap (as BuildPartInterface takes it)
      const auto outer = std::find_if(spec.parts.begin(), spec.parts.end(), [&](const PartSpec& p) { return p.name == i.outer; });
      if (outer == spec.parts.end()) continue;  // BuildLoads reports it (case_checks::InterfaceParts)
      from = std::max(outer->base_x_m, part.base_x_m);
      to = std::min(outer->base_x_m + PartLength(*outer), part.base_x_m + PartLength(part));
    }
    for (double x_G : {from, to}) out.push_back(x_G - part.base_x_m);
  }
  return out;
}

}  // namespace

ShotMesh::ShotMesh(const CaseSpec& spec) {
  if (spec.run.shot_model == RunSpec::ShotModel::kRigid) {
    std::vector<PartMesh> flexible;
    for (const PartSpec& ps : spec.parts) {
      flexible.push_back(BuildPartMesh(ps, RequiredStations(spec, ps)));
      fused_part_names_.push_back(ps.name);
      fused_part_base_G_.push_back(flexible.back().nodes.front().p0_GN_G);
    }
    part_first_node_.push_back(0);
    parts_.push_back(CollapseToRigid(flexible, "shot"));
    node_count_ = 1;
  } else {
    for (const PartSpec& ps : spec.parts) {
      part_first_node_.push_back(node_count_);
      PartMesh mesh = BuildPartMesh(ps, RequiredStations(spec, ps));
      parts_.push_back(ps.model == PartSpec::Model::kRigid ? CollapseToRigid(std::span(&mesh, 1), ps.name) : std::move(mesh));
      node_count_ += parts_.back().NodeCount();
    }
  }
  if (spec.bore.present) bore_ = std::make_shared<RigidBore>(spec.bore);
  if (spec.barrel.present) barrel_ = BuildBarrelMesh(spec.barrel);
}

int ShotMesh::PartOfNode(int g) const {
  int p = 0;
  while (p + 1 < static_cast<int>(parts_.size()) && part_first_node_[static_cast<size_t>(p) + 1] <= g) ++p;
  return p;
}

const MeshNode& ShotMesh::Node(int g) const {
  if (g >= node_count_) return barrel_->nodes[static_cast<size_t>(g - node_count_)];
  const int p = PartOfNode(g);
  return parts_[static_cast<size_t>(p)].nodes[static_cast<size_t>(g - part_first_node_[static_cast<size_t>(p)])];
}

std::string ShotMesh::NodeLabel(int g) const {
  if (g >= node_count_) return "barrel.node[" + std::to_string(g - node_count_) + "]";
  const int part = PartOfNode(g);
  return parts_[static_cast<size_t>(part)].name + ".node[" + std::to_string(g - part_first_node_[static_cast<size_t>(part)]) + "]";
}

int ShotMesh::ResolveNode(const NodeRef& ref) const {
  int part = -1;
  if (ref.part.empty() || FusedRigid()) {
    if (FusedRigid()) return 0;
    if (parts_.size() != 1) throw std::invalid_argument("a node reference needs 'part' when there are several parts");
    part = 0;
  } else {
    for (size_t i = 0; i < parts_.size(); ++i)
      if (parts_[i].name == ref.part) part = static_cast<int>(i);
    if (part < 0 && FusedRigid()) part = PartIndex(ref.part);  // any part of the fused body
    if (part < 0) throw std::invalid_argument("no part named '" + ref.part + "'");
  }
  const PartMesh& mesh = parts_[static_cast<size_t>(part)];
  int node = 0;
  if (ref.x_m) {
    node = mesh.NearestNode(*ref.x_m);
  } else if (ref.node) {
    node = *ref.node;
    if (node < 0 || node >= mesh.NodeCount())
      throw std::invalid_argument("node " + std::to_string(node) + " outside 0.." +
                                  std::to_string(mesh.NodeCount() - 1) + " of part '" + mesh.name + "'");
  } else {
    throw std::invalid_argument("a node reference needs 'node' or 'x'");
  }
  return GlobalNode(part, node);
}

int ShotMesh::PartIndex(const std::string& name) const {
  if (name.empty()) return 0;
  if (FusedRigid()) {
    for (const auto& n : fused_part_names_)
      if (n == name) return 0;
  }
  for (size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("no part named '" + name + "'");
}

ShotMesh::Attachment ShotMesh::Attach(const std::string& part_name, double station_m, double y_L, double z_L) const {
  const int part = PartIndex(part_name);
  if (FusedRigid()) {
    size_t k = 0;
    while (k + 1 < fused_part_names_.size() && !part_name.empty() && fused_part_names_[k] != part_name) ++k;
    // The body's axes are G's at the start: the offset is the reference point from the CG.
    const Vec3<double> point = fused_part_base_G_[k] + Vec3<double>(station_m, y_L, z_L);
    return {0, point - parts_[0].nodes[0].p0_GN_G};
  }
  const PartMesh& mesh = parts_[static_cast<size_t>(part)];
  const int local = mesh.NearestNode(station_m);
  return {GlobalNode(part, local),
          Vec3<double>(station_m - mesh.nodes[static_cast<size_t>(local)].station_m, y_L, z_L)};
}

MaterialPoint ShotMesh::PointAt(const std::string& part_name, double station_m, double y_L, double z_L) const {
  const int part = PartIndex(part_name);
  const PartMesh& mesh = parts_[static_cast<size_t>(part)];
  if (FusedRigid() || mesh.rigid) {
    const Attachment at = Attach(part_name, station_m, y_L, z_L);
    return {{at.node, at.node}, 0.0, false, at.offset_L};
  }
  // The element whose span holds the station (the last one at the front end).
  int e = 0;
  while (e + 1 < mesh.ElementCount() && station_m > mesh.nodes[static_cast<size_t>(e) + 1].station_m) ++e;
  const double sa = mesh.nodes[static_cast<size_t>(e)].station_m, sb = mesh.nodes[static_cast<size_t>(e) + 1].station_m;
  MaterialPoint mp;
  mp.nodes = {GlobalNode(part, e), GlobalNode(part, e + 1)};
  mp.xi = std::clamp((station_m - sa) / (sb - sa), 0.0, 1.0);
  mp.on_element = true;
  mp.offset_L = Vec3<double>(0.0, y_L, z_L);
  return mp;
}

NodeKinematics<double> ShotMesh::ReferenceKinematics(int global_node) const {
  const MeshNode& n = Node(global_node);
  return {n.p0_GN_G, Vec3<double>::Zero(), n.q0_GL, Vec3<double>::Zero()};
}

double ShotMesh::TotalMass_kg() const {
  double m = 0.0;
  for (const auto& p : parts_) m += p.TotalMass_kg();
  return m;
}

double ShotMesh::PolarInertia_kg_m2() const {
  double j = 0.0;
  for (const PartMesh& p : parts_)
    for (const MeshNode& n : p.nodes) j += n.inertia_L_kg_m2(0);
  return j;
}

}  // namespace shotdyn
