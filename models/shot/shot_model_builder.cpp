#include "models/shot/shot_model_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "models/barrel/barrel_contributions.h"
#include "models/barrel/barrel_loads.h"
#include "models/barrel/barrel_model.h"
#include "models/barrel/sliding_bearing.h"
#include "models/contact/band_contact.h"
#include "models/coupling/band_barrel_contact.h"
#include "models/coupling/rifling_barrel_coupling.h"
#include "models/loads/build_loads.h"
#include "models/loads/nodal_force.h"
#include "models/shot/beam_contribution.h"
#include "models/shot/constant_force_contribution.h"
#include "models/shot/load_contribution.h"
#include "models/shot/node_inertia.h"
#include "models/shot/pin.h"
#include "models/shot/spin_drive.h"

namespace shotdyn {
namespace {

void AddNodesAndElements(const CaseSpec& spec, ShotModelContents& c) {
  const ShotMesh& mesh = c.mesh;
  int node = 0;
  for (const PartMesh& p : mesh.Parts())
    for (const MeshNode& n : p.nodes)
      c.contributions.push_back(std::make_unique<NodeInertia>(NodeInertiaData{
          node++, n.mass_kg, n.inertia_L_kg_m2, p.damping.nodal_linear_per_s,
          p.damping.nodal_angular_per_s, spec.run.test_only_gyroscopic_factor}));
  // The residual passes the nodes' rates to every element once any part is damped.
  const bool any_damped = std::any_of(mesh.Parts().begin(), mesh.Parts().end(), [](const PartMesh& p) {
    return p.ElementCount() > 0 && p.damping.stiffness_proportional_s > 0.0;
  });
  for (size_t p = 0; p < mesh.Parts().size(); ++p) {
    const PartMesh& part = mesh.Parts()[p];
    for (int e = 0; e < part.ElementCount(); ++e) {
      const int a = mesh.GlobalNode(static_cast<int>(p), e);
      auto beam = std::make_unique<BeamContribution>(
          "beam element " + part.name + "[" + std::to_string(e) + "]", part.elements[static_cast<size_t>(e)], a, a + 1,
          part.damping.stiffness_proportional_s > 0.0, any_damped);
      c.views.beams.push_back(beam.get());
      c.contributions.push_back(std::move(beam));
    }
  }
}

PinData ResolvePin(const PinSpec& ps, size_t index, const ShotMesh& mesh, int& size) {
  PinData pin;
  pin.node = mesh.ResolveNode(ps.at);
  pin.name = "pin[" + std::to_string(index) + "] at " + mesh.NodeLabel(pin.node);
  pin.components = ps.mode == PinSpec::Mode::kPoint ? std::vector<int>{0, 1, 2} : std::vector<int>{1, 2};
  pin.target = mesh.Node(pin.node).p0_GN_G;
  if (ps.mode == PinSpec::Mode::kAxis) {
    // The initial-condition computation moves only multipliers, so the node must start on the axis.
    const double off_axis = pin.target.tail<2>().norm();
    if (off_axis > 1e-12 * std::max(1.0, std::abs(pin.target(0))))
      throw std::invalid_argument("key 'pin[" + std::to_string(index) + "]': mode \"axis\" at " + mesh.NodeLabel(pin.node) +
                                  ": the node starts " + std::to_string(off_axis) +
                                  " m off the bore axis (its bow offset); an axis pin needs a node on the axis");
    pin.target.tail<2>().setZero();
  }
  pin.constraint = ps.method == PinSpec::Method::kConstraint;
  pin.stiffness_n_m = ps.stiffness_n_m;
  pin.damping_n_s_m = ps.damping_n_s_m;
  if (!pin.constraint && pin.stiffness_n_m <= 0.0) {
    // Default penalty: 1e4 × the bending stiffness 12 EI / l³ of the stiffest adjacent element,
    // so the support yields ~1e-4 of the element's own deflection; ζ = 0.5 keeps its mode quiet.
    const int part = mesh.PartOfNode(pin.node);
    const PartMesh& pm = mesh.Parts()[static_cast<size_t>(part)];
    const int local = pin.node - mesh.GlobalNode(part, 0);
    double k = 0.0;
    for (int e : {local - 1, local})
      if (e >= 0 && e < pm.ElementCount()) {
        const auto& s = pm.elements[static_cast<size_t>(e)].stiffness;
        k = std::max(k, 12.0 * s.ei_n_m2 / (s.length_m * s.length_m * s.length_m));
      }
    pin.stiffness_n_m = 1e4 * k;
    if (pin.damping_n_s_m <= 0.0) pin.damping_n_s_m = 2.0 * 0.5 * std::sqrt(pin.stiffness_n_m * mesh.Node(pin.node).mass_kg);
  }
  if (pin.constraint) {
    pin.lambda0 = size;
    size += static_cast<int>(pin.components.size());
    pin.mu0 = size;
    size += static_cast<int>(pin.components.size());
  }
  return pin;
}

void AddSupports(const CaseSpec& spec, ShotModelContents& c) {
  for (size_t i = 0; i < spec.pins.size(); ++i) {
    auto pin = std::make_unique<Pin>(ResolvePin(spec.pins[i], i, c.mesh, c.size));
    c.views.pins.push_back(pin.get());
    c.contributions.push_back(std::move(pin));
  }
  for (size_t i = 0; i < spec.drives.size(); ++i) {
    const int node = c.mesh.ResolveNode(spec.drives[i].at);
    auto drive = std::make_unique<SpinDrive>("spin_drive[" + std::to_string(i) + "] at " + c.mesh.NodeLabel(node), node,
                                             spec.drives[i], c.size++);
    c.views.drives.push_back(drive.get());
    c.contributions.push_back(std::move(drive));
  }
  for (size_t i = 0; i < c.views.drives.size(); ++i) {
    const double rate0 = spec.initial.spin_rate_rad_s + spec.initial.angular_velocity_x_rad_s;
    const double drive0 = c.views.drives[i]->Rate(0.0);
    if (std::abs(drive0 - rate0) > 1e-9 * std::max(1.0, std::abs(drive0)))
      throw std::invalid_argument("key 'spin_drive[" + std::to_string(i) + "].spin_rate': its rate at t = 0 (" + std::to_string(drive0) +
                                  " rad/s) differs from the initial spin rate (" + std::to_string(rate0) +
                                  " rad/s); set initial.spin_rate to match");
  }
}

void AddLoads(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads, ShotModelContents& c) {
  CaseLoads built = BuildLoads(spec, c.mesh);
  c.views.bands = std::move(built.bands);
  c.views.band_contributions.assign(c.views.bands.size(), nullptr);
  c.views.constant_forces = std::move(built.constant_forces);
  c.views.interface_links = std::move(built.interface_links);
  c.views.rifling = built.rifling;
  for (auto& load : extra_loads) built.loads.push_back(std::move(load));
  // The constant forces appear among the loads in the order of their list (BuildLoads).
  size_t next_constant = 0;
  for (auto& load : built.loads) {
    if (load->Nodes().size() > static_cast<size_t>(kMaxLoadNodes))
      throw std::invalid_argument(load->Name() + " acts on " + std::to_string(load->Nodes().size()) +
                                  " nodes; a load may act on at most " + std::to_string(kMaxLoadNodes));
    for (int n : load->Nodes())
      if (n < 0 || n >= c.mesh.StateNodeCount())
        throw std::invalid_argument(load->Name() + " refers to node " + std::to_string(n) + ", outside the model");
    c.views.loads.push_back(load.get());
    const Load* viewed = load.get();
    const ConstantNodalForce* constant = nullptr;
    if (next_constant < c.views.constant_forces.size() &&
        static_cast<const Load*>(c.views.constant_forces[next_constant]) == viewed)
      constant = c.views.constant_forces[next_constant++];
    auto contribution = LoadAsContribution(std::move(load), constant);
    for (size_t b = 0; b < c.views.bands.size(); ++b)
      if (c.views.bands[b] == viewed) c.views.band_contributions[b] = contribution.get();
    c.contributions.push_back(std::move(contribution));
  }
}

/// The barrel's contributions after the shot's nodes and elements; returns its loads with
/// output channels (bearings, recoil), which join the model's loads after the case's (launch.csv).
std::vector<const Load*> AddBarrel(const CaseSpec& spec, ShotModelContents& c) {
  std::vector<const Load*> reported;
  const PartMesh* barrel = c.mesh.Barrel();
  if (barrel == nullptr) return reported;
  BarrelContributionOptions o;
  o.first_node = c.mesh.BarrelFirstNode();
  o.gyro_factor = spec.run.test_only_gyroscopic_factor;
  BarrelContributionViews made;
  AddBarrelContributions(spec.barrel, *barrel, spec.gravity, o, c.contributions, &made);
  for (const Load* load : made.loads) {
    c.views.barrel_loads.push_back(load);
    if (load->ChannelCount() > 0) reported.push_back(load);
  }
  c.views.bearings = std::move(made.bearings);
  return reported;
}

/// p × bore area on the breech, from the shot's base pressure curve (after the loads).
void AddBreechPressure(const CaseSpec& spec, ShotModelContents& c) {
  if (c.mesh.Barrel() == nullptr || !spec.barrel.breech_pressure || spec.pressure.curve == PressureSpec::Curve::kNone) return;
  const ShotMesh::Attachment at = c.mesh.Attach(spec.pressure.part, 0.0);
  const PartSpec* part = &spec.parts.front();
  for (const PartSpec& p : spec.parts)
    if (p.name == spec.pressure.part) part = &p;
  PressureSpec p = spec.pressure;
  p.area_m2 = std::numbers::pi * spec.bore.radius_m * spec.bore.radius_m;
  auto breech = std::make_unique<BreechPressure>(c.mesh.BarrelFirstNode(), at.node, at.offset_L, p, part->base_x_m,
                                                 spec.bore.muzzle_x_m);
  c.views.breech_pressure = breech.get();
  c.views.barrel_loads.push_back(breech.get());
  c.contributions.push_back(std::make_unique<LoadContribution>(std::move(breech)));
}

/// With a [barrel], every band bears on it (BandBarrelContact: the band's law against the
/// barrel element under it, the reaction shared back), over the elements the band can reach:
/// from its place at rest (less 0.1 m) to the muzzle plus the recoil's reach.
void AddBarrelBands(const CaseSpec& spec, ShotModelContents& c) {
  const PartMesh* barrel = c.mesh.Barrel();
  if (barrel == nullptr || spec.bands.empty()) return;
  const BeamPath path = BarrelPath(*barrel, c.mesh.BarrelFirstNode());
  const TwistLaw twist = TwistLaw::FromSpec(spec.rifling, spec.bore);
  for (const BandSpec& b : spec.bands) {
    BandContactParams p = MakeBandParams(spec, c.mesh, b, twist);
    const MaterialPoint& mp = p.point;
    const double x0 = MaterialPointKinematics<double>(mp, c.mesh.ReferenceKinematics(mp.nodes[0]),
                                                      c.mesh.ReferenceKinematics(mp.nodes[1])).r_G(0);
    const std::array<int, 2> range = path.ElementsMeeting(x0 - 0.1, spec.bore.muzzle_x_m + spec.barrel.recoil.max_stroke_m);
    auto band = std::make_unique<BandBarrelContact>(std::move(p), path, spec.bore.radius_m, twist, range);
    c.views.barrel_bands.push_back(band.get());
    c.contributions.push_back(std::move(band));
  }
  // Engraved rifling: the grooves are cut in the barrel, so the coupling acts on both.
  if (spec.rifling.type == RiflingSpec::Type::kEngraved) {
    const BandSpec* band = nullptr;
    for (const BandSpec& b : spec.bands)
      if (b.name == spec.rifling.band) band = &b;
    if (band == nullptr) throw std::invalid_argument("key 'bore.rifling.band': no band named '" + spec.rifling.band + "'");
    const MaterialPoint mp = c.mesh.PointAt(band->part, band->station_m, band->offset_y_m, band->offset_z_m);
    const double x0 = MaterialPointKinematics<double>(mp, c.mesh.ReferenceKinematics(mp.nodes[0]),
                                                      c.mesh.ReferenceKinematics(mp.nodes[1])).r_G(0);
    const std::array<int, 2> range = path.ElementsMeeting(x0 - 0.1, spec.bore.muzzle_x_m + spec.barrel.recoil.max_stroke_m);
    auto rifling = std::make_unique<RiflingBarrelCoupling>(band->name, mp, twist,
                                                           c.mesh.PolarInertia_kg_m2() / spec.rifling.coupling_time_s,
                                                           band->width_m, path, range);
    c.views.barrel_rifling.push_back(rifling.get());
    c.contributions.push_back(std::move(rifling));
  }
}

/// The barrel's initial state: drooped under gravity when barrel.droop, else at rest in place.
std::vector<double> BarrelInitialState(const CaseSpec& spec, const ShotMesh& mesh) {
  if (mesh.Barrel() == nullptr) return {};
  const bool weighed = spec.gravity.gx != 0.0 || spec.gravity.gy != 0.0 || spec.gravity.gz != 0.0;
  if (spec.barrel.droop && weighed) return SolveStaticDroop(spec.barrel, spec.gravity).y;
  const BarrelModel alone(spec.barrel, spec.gravity);
  std::vector<double> y(static_cast<size_t>(alone.Size())), yp(y.size());
  alone.InitialState(0.0, y, yp);
  return y;
}

/// Spin reference: explicit (by node or x), else the first drive on the reference part,
/// else that part's rear node.
int SpinReferenceNode(const CaseSpec& spec, const ShotModelContents& c) {
  const std::string& reference_part =
      spec.run.spin_reference_part.empty() ? spec.parts.front().name : spec.run.spin_reference_part;
  if (spec.run.spin_reference_node || spec.run.spin_reference_x_m)
    return c.mesh.ResolveNode(NodeRef{reference_part, spec.run.spin_reference_x_m ? std::nullopt : spec.run.spin_reference_node,
                                      spec.run.spin_reference_x_m});
  const auto drive = std::find_if(spec.drives.begin(), spec.drives.end(), [&](const SpinDriveSpec& d) {
    return d.at.part == reference_part || (d.at.part.empty() && spec.parts.size() == 1);
  });
  return drive != spec.drives.end() ? c.views.drives[static_cast<size_t>(drive - spec.drives.begin())]->Node()
                                    : c.mesh.ResolveNode(NodeRef{reference_part, 0, std::nullopt});
}

}  // namespace

ShotModelContents BuildShotModel(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads) {
  ShotModelContents c(ShotMesh{spec});
  c.initial = spec.initial;
  c.size = kNodeStateSize * c.mesh.StateNodeCount();
  AddNodesAndElements(spec, c);
  const std::vector<const Load*> barrel_loads = AddBarrel(spec, c);
  AddSupports(spec, c);
  AddLoads(spec, std::move(extra_loads), c);
  c.views.loads.insert(c.views.loads.end(), barrel_loads.begin(), barrel_loads.end());
  AddBarrelBands(spec, c);
  AddBreechPressure(spec, c);
  c.barrel_y0 = BarrelInitialState(spec, c.mesh);
  c.spin_reference_node = SpinReferenceNode(spec, c);
  return c;
}

}  // namespace shotdyn
