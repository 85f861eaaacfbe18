#include "models/loads/build_loads.h"
#include "models/loads/load_registry.h"

#include "lib/io/case_checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "models/contact/band_contact.h"
#include "models/loads/base_pressure.h"
#include "models/loads/nodal_force.h"
#include "models/loads/part_interface.h"
#include "models/loads/rifling_coupling.h"
#include "models/loads/timed_nodal_force.h"
#include "models/shot/shot_mesh.h"

namespace shotdyn {
namespace {

void AddConstantForce(std::unique_ptr<ConstantNodalForce> force, CaseLoads& out) {
  out.constant_forces.push_back(force.get());
  out.loads.push_back(std::move(force));
}

/// Unit band axis in the part's local axes, tilted by small angles about y_L and z_L.
Vec3<double> TiltedAxis(double tilt_y_rad, double tilt_z_rad) {
  const Quat<double> q = QuatMultiply<double>(QuatFromRotationVector(Vec3<double>(0, 0, tilt_z_rad)),
                                              QuatFromRotationVector(Vec3<double>(0, tilt_y_rad, 0)));
  return QuatToMatrix<double>(q).col(0);
}

}  // namespace

BandContactParams MakeBandParams(const CaseSpec& spec, const ShotMesh& model, const BandSpec& b, const TwistLaw& twist) {
  BandContactParams p;
  p.name = b.name;
  p.point = model.PointAt(b.part, b.station_m, b.offset_y_m, b.offset_z_m);
  p.axis_L = TiltedAxis(b.tilt_y_rad, b.tilt_z_rad);
  p.clearance_m = b.clearance_m;
  p.stiffness = b.stiffness;
  p.exponent = b.exponent;
  p.damping_n_s_m = b.damping_n_s_m;
  p.tilt_stiffness_n_m_rad = b.tilt_stiffness_n_m_rad;
  p.width_m = b.width_m;
  p.radius_m = b.band_radius_m > 0 ? b.band_radius_m : spec.bore.radius_m - b.clearance_m;
  p.friction_axial = b.friction;
  p.friction_circumferential = b.friction_circumferential >= 0 ? b.friction_circumferential : b.friction;
  p.seat_force_n = b.seat_force_n;
  p.smoothing_m = b.smoothing_m;
  p.slip_velocity_m_s = b.slip_velocity_m_s;
  p.grooves_turn = spec.rifling.type == RiflingSpec::Type::kSlipping && spec.rifling.band == b.name;
  p.twist = twist;
  return p;
}

namespace {

void AddBands(const CaseSpec& spec, const ShotMesh& model, CaseLoads& out) {
  if (const std::string e = case_checks::BandsWithoutBore(spec.bands.size(), spec.bore); !e.empty())
    throw std::invalid_argument("key 'band': " + e);
  if (spec.rifling.type != RiflingSpec::Type::kSmooth)
    if (const std::string e = case_checks::RiflingBand(spec.rifling.band, spec.bands); !e.empty())
      throw std::invalid_argument("key 'bore.rifling.band': " + e);
  if (spec.bands.empty()) return;
  const TwistLaw twist = TwistLaw::FromSpec(spec.rifling, spec.bore);
  for (const BandSpec& b : spec.bands) {
    // With a [barrel] the bands bear on it instead (BuildShotModel: BandBarrelContact).
    if (spec.barrel.present) continue;
    BandContactParams p = MakeBandParams(spec, model, b, twist);
    auto band = std::make_unique<BandContact>(std::move(p), model.GetBore());
    out.bands.push_back(band.get());
    out.loads.push_back(std::move(band));
  }
  // With a [barrel] the grooves are the barrel's (BuildShotModel: RiflingBarrelCoupling).
  if (spec.rifling.type == RiflingSpec::Type::kEngraved && !spec.barrel.present) {
    const BandSpec* band = &spec.bands.front();  // the one named, which exists (checked above)
    for (const BandSpec& b : spec.bands)
      if (b.name == spec.rifling.band) band = &b;
    const double c = model.PolarInertia_kg_m2() / spec.rifling.coupling_time_s;
    auto rifling = std::make_unique<RiflingCoupling>(
        band->name, model.PointAt(band->part, band->station_m, band->offset_y_m, band->offset_z_m), twist, c,
        spec.bore.muzzle_x_m, band->width_m);
    out.rifling = rifling.get();
    out.loads.push_back(std::move(rifling));
  }
}

void AddPressure(const CaseSpec& spec, const ShotMesh& model, CaseLoads& out) {
  if (spec.pressure.curve == PressureSpec::Curve::kNone) return;
  const ShotMesh::Attachment at = model.Attach(spec.pressure.part, 0.0);
  const PartSpec* part = &spec.parts.front();
  for (const PartSpec& p : spec.parts)
    if (p.name == spec.pressure.part) part = &p;
  const double base_x0 = part->base_x_m;
  const double muzzle = model.GetBore() ? model.GetBore()->MuzzleX_m() : std::numeric_limits<double>::infinity();
  PressureSpec p = spec.pressure;
  if (p.area_m2 <= 0.0 && !spec.bore.present)
    throw std::invalid_argument("key 'pressure.area': expected " + std::string(case_checks::kPressureAreaExpectation));
  if (p.area_m2 <= 0.0) p.area_m2 = case_checks::DefaultPressureArea_m2(spec.bore);
  out.loads.push_back(std::make_unique<BasePressure>(p, at.node, at.offset_L, base_x0, muzzle));
}

void AddBodyForces(const CaseSpec& spec, const ShotMesh& model, CaseLoads& out) {
  const Vec3<double> g(spec.gravity.gx, spec.gravity.gy, spec.gravity.gz);
  if (g.squaredNorm() > 0.0)
    for (int n = 0; n < model.NodeCount(); ++n)
      AddConstantForce(std::make_unique<ConstantNodalForce>("gravity at " + model.NodeLabel(n), n, model.Node(n).mass_kg * g), out);
  for (const DistributedForceSpec& d : spec.distributed_forces) {
    const int part = model.PartIndex(d.part);
    const PartMesh& mesh = model.Parts()[static_cast<size_t>(part)];
    if (mesh.rigid) {  // the whole part's share on the body's node (fused or one rigid part)
      double length = mesh.length_m;
      for (const PartSpec& p : spec.parts)
        if (p.name == d.part) length = PartLength(p);
      const int node = model.GlobalNode(part, 0);
      out.loads.push_back(std::make_unique<TimedNodalForce>("distributed force on " + d.part, node,
                                                        Vec3<double>(d.force_per_length_n_m * length, 0, 0), d.table_t_s,
                                                        d.table_scale));
      continue;
    }
    for (int i = 0; i < mesh.NodeCount(); ++i) {
      // Tributary length: half of each adjacent element.
      const auto& st = mesh.nodes;
      const double lo = i > 0 ? st[static_cast<size_t>(i) - 1].station_m : st[0].station_m;
      const double hi = i + 1 < mesh.NodeCount() ? st[static_cast<size_t>(i) + 1].station_m : st.back().station_m;
      const double l = 0.5 * (hi - lo);
      const int node = model.GlobalNode(part, i);
      out.loads.push_back(std::make_unique<TimedNodalForce>("distributed force at " + model.NodeLabel(node), node,
                                                        Vec3<double>(d.force_per_length_n_m * l, 0, 0), d.table_t_s,
                                                        d.table_scale));
    }
  }
}

}  // namespace

CaseLoads BuildLoads(const CaseSpec& spec, const ShotMesh& model) {
  CaseLoads out;
  for (size_t i = 0; i < spec.forces.size(); ++i) {
    const NodalForceSpec& fs = spec.forces[i];
    const int node = model.ResolveNode(fs.at);
    AddConstantForce(std::make_unique<ConstantNodalForce>("nodal_force[" + std::to_string(i) + "] at " + model.NodeLabel(node), node,
                                                          Vec3<double>(fs.fx_n, fs.fy_n, fs.fz_n),
                                                          Vec3<double>(fs.mx_n_m, fs.my_n_m, fs.mz_n_m)),
                     out);
  }
  AddBodyForces(spec, model, out);
  AddPressure(spec, model, out);
  AddBands(spec, model, out);
  // A fused rigid shot has its interfaces inside the one body.
  for (size_t i = 0; i < spec.interfaces.size() && !model.FusedRigid(); ++i) {
    if (const case_checks::Failure f = case_checks::InterfaceParts(spec.interfaces[i], spec.parts, spec.run.shot_model))
      throw std::invalid_argument("key 'interface[" + std::to_string(i) + "]." + f.key + "': " + f.expectation);
    for (auto& link : BuildPartInterface(spec.interfaces[i], i, model)) {
      out.interface_links.push_back(link.get());
      out.loads.push_back(std::move(link));
    }
  }
  for (auto& user : BuildUserLoads(spec, model)) out.loads.push_back(std::move(user));
  return out;
}

}  // namespace shotdyn
