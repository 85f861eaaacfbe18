#include "models/shot/shot_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/AutoDiff>

#include "models/contact/band_contact.h"
#include "models/loads/build_loads.h"
#include "models/loads/nodal_force.h"

namespace shotdyn {
namespace {

using Index = CscPattern::Index;
namespace off = node_offset;

/// Gain α [1/s] of the norm-drift term α (1 − |q|²) q in the quaternion kinematics. It acts
/// only along q, so the rotation q/|q| (and every force) is unchanged, while |q| relaxes to 1
/// with time constant 1/(2α), which keeps the drift bounded over long runs. 100 s⁻¹ is slow
/// next to the beam's frequencies (no added stiffness) yet fast next to a firing.
constexpr double kQuatNormGain = 100.0;

Index Row(int node, int block, int k) { return static_cast<Index>(kNodeStateSize) * node + block + k; }

/// a(q) = R(q)ᵀ e_x: the bore axis x_G expressed in the node's local axes.
template <class S>
Vec3<S> BoreAxisInLocal(const Quat<S>& q) {
  return QuatToMatrix<S>(q).row(0).transpose();
}

/// ∂a/∂q (3×4) by forward-mode AD.
Eigen::Matrix<double, 3, 4> BoreAxisInLocalJacobian(const Quat<double>& q) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Vector4d>;
  Quat<Ad> qa;
  for (int j = 0; j < 4; ++j) qa(j) = Ad(q(j), 4, j);
  const Vec3<Ad> a = BoreAxisInLocal<Ad>(qa);
  Eigen::Matrix<double, 3, 4> jac;
  for (int i = 0; i < 3; ++i) jac.row(i) = a(i).derivatives().transpose();
  return jac;
}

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
      if (outer == spec.parts.end()) continue;  // BuildPartInterface reports it
      from = std::max(outer->base_x_m, part.base_x_m);
      to = std::min(outer->base_x_m + PartLength(*outer), part.base_x_m + PartLength(part));
    }
    for (double x_G : {from, to}) out.push_back(x_G - part.base_x_m);
  }
  return out;
}

}  // namespace

struct ShotModel::Impl {
  struct Element {
    const BeamElementData* data;
    int node_a, node_b;  // global
    BlockScatter state_scatter;  // rows [v_a, v_b, ω_a, ω_b] × cols [p_a, p_b, q_a, q_b]
    BlockScatter rate_scatter;   // rows as above × cols [v_a, v_b, ω_a, ω_b] (damped only)
  };
  struct NodeScatter {
    Index pp[3], pv[3], vv[3];  // diagonal entries
    BlockScatter qq, qw, ww;
  };
  struct Pin {
    int node;
    std::vector<int> components;  // 0 = x, 1 = y, 2 = z
    Vec3<double> target;
    bool constraint;
    double stiffness, damping;
    int lambda0 = 0, mu0 = 0;  // first multiplier indices (constraint only)
    std::vector<Index> nz_p_mu, nz_v_lambda, nz_lambda_v, nz_mu_p, nz_vp, nz_vv;
  };
  struct Drive {
    int node;
    SpinDriveSpec spec;
    int lambda = 0;
    BlockScatter w_q;            // ω rows × q cols
    Index w_lambda[3];           // ω rows × λ col
    BlockScatter lambda_qw;      // λ row × [q (4), ω (3)]
  };
  struct LoadSlot {
    std::unique_ptr<Load> load;
    BlockScatter scatter;  // rows [v, ω] per node × cols [p, v, q, ω] per node
  };
  std::vector<Element> elements;
  std::vector<NodeScatter> node_scatter;
  std::vector<double> mass;
  std::vector<Vec3<double>> inertia;
  std::vector<double> c_lin, c_ang;  // nodal damping per unit mass / inertia [1/s]
  double gyro_factor = 1.0;  // RunSpec::test_only_gyroscopic_factor (1 = physics)
  std::vector<Pin> pins;
  std::vector<Drive> drives;
  std::vector<LoadSlot> loads;
  bool any_stiffness_damping = false;
};

ShotModel::~ShotModel() = default;

int ShotModel::PartOfNode(int g) const {
  int p = 0;
  while (p + 1 < static_cast<int>(parts_.size()) && part_first_node_[static_cast<size_t>(p) + 1] <= g) ++p;
  return p;
}

const MeshNode& ShotModel::Node(int g) const {
  const int p = PartOfNode(g);
  return parts_[static_cast<size_t>(p)].nodes[static_cast<size_t>(g - part_first_node_[static_cast<size_t>(p)])];
}

int ShotModel::ResolveNode(const NodeRef& ref) const {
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

int ShotModel::PartIndex(const std::string& name) const {
  if (name.empty()) return 0;
  if (FusedRigid()) {
    for (const auto& n : fused_part_names_)
      if (n == name) return 0;
  }
  for (size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("no part named '" + name + "'");
}

ShotModel::Attachment ShotModel::Attach(const std::string& part_name, double station_m, double y_L, double z_L) const {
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

MaterialPoint ShotModel::PointAt(const std::string& part_name, double station_m, double y_L, double z_L) const {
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

NodeKinematics<double> ShotModel::ReferenceKinematics(int global_node) const {
  const MeshNode& n = Node(global_node);
  return {n.p0_GN_G, Vec3<double>::Zero(), n.q0_GL, Vec3<double>::Zero()};
}

double ShotModel::PolarInertia_kg_m2() const {
  double j = 0.0;
  for (const Vec3<double>& i : impl_->inertia) j += i(0);
  return j;
}

size_t ShotModel::DriveCount() const { return impl_->drives.size(); }

double ShotModel::DriveRate(size_t i, double t) const {
  const SpinDriveSpec& s = impl_->drives[i].spec;
  if (s.table_t_s.empty()) return s.spin_rate_rad_s + s.spin_accel_rad_s2 * t;
  const auto& tt = s.table_t_s;
  if (t <= tt.front()) return s.table_rate_rad_s.front();
  if (t >= tt.back()) return s.table_rate_rad_s.back();
  const size_t k = static_cast<size_t>(std::upper_bound(tt.begin(), tt.end(), t) - tt.begin()) - 1;
  const double w = (t - tt[k]) / (tt[k + 1] - tt[k]);
  return s.table_rate_rad_s[k] + w * (s.table_rate_rad_s[k + 1] - s.table_rate_rad_s[k]);
}

double ShotModel::TotalMass_kg() const {
  double m = 0.0;
  for (const auto& p : parts_) m += p.TotalMass_kg();
  return m;
}

ShotModel::ShotModel(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads) : impl_(std::make_unique<Impl>()), initial_(spec.initial) {
  Impl& im = *impl_;
  im.gyro_factor = spec.run.test_only_gyroscopic_factor;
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
  for (const PartMesh& p : parts_)
    for (const MeshNode& n : p.nodes) {
      im.mass.push_back(n.mass_kg);
      im.inertia.push_back(n.inertia_L_kg_m2);
      im.c_lin.push_back(p.damping.nodal_linear_per_s);
      im.c_ang.push_back(p.damping.nodal_angular_per_s);
    }

  if (spec.bore.present) bore_ = std::make_shared<RigidBore>(spec.bore);
  int size = kNodeStateSize * node_count_;
  // Pins.
  for (const PinSpec& ps : spec.pins) {
    Impl::Pin pin;
    pin.node = ResolveNode(ps.at);
    pin.components = ps.mode == PinSpec::Mode::kPoint ? std::vector<int>{0, 1, 2} : std::vector<int>{1, 2};
    pin.target = Node(pin.node).p0_GN_G;
    if (ps.mode == PinSpec::Mode::kAxis) {
      // The initial-condition computation moves only multipliers, so the node must start on the axis.
      const double off_axis = pin.target.tail<2>().norm();
      if (off_axis > 1e-12 * std::max(1.0, std::abs(pin.target(0))))
        throw std::invalid_argument("key 'pin[" + std::to_string(im.pins.size()) + "]': mode \"axis\" at " + NodeLabel(pin.node) +
                                    ": the node starts " + std::to_string(off_axis) +
                                    " m off the bore axis (its bow offset); an axis pin needs a node on the axis");
      pin.target.tail<2>().setZero();
    }
    pin.constraint = ps.method == PinSpec::Method::kConstraint;
    pin.stiffness = ps.stiffness_n_m;
    pin.damping = ps.damping_n_s_m;
    if (!pin.constraint && pin.stiffness <= 0.0) {
      // Default penalty: 1e4 × the bending stiffness 12 EI / l³ of the stiffest adjacent element,
      // so the support yields ~1e-4 of the element's own deflection; ζ = 0.5 keeps its mode quiet.
      const int part = PartOfNode(pin.node);
      const PartMesh& mesh = parts_[static_cast<size_t>(part)];
      const int local = pin.node - part_first_node_[static_cast<size_t>(part)];
      double k = 0.0;
      for (int e : {local - 1, local})
        if (e >= 0 && e < mesh.ElementCount()) {
          const auto& s = mesh.elements[static_cast<size_t>(e)].stiffness;
          k = std::max(k, 12.0 * s.ei_n_m2 / (s.length_m * s.length_m * s.length_m));
        }
      pin.stiffness = 1e4 * k;
      if (pin.damping <= 0.0) pin.damping = 2.0 * 0.5 * std::sqrt(pin.stiffness * im.mass[static_cast<size_t>(pin.node)]);
    }
    if (pin.constraint) {
      pin.lambda0 = size;
      size += static_cast<int>(pin.components.size());
      pin.mu0 = size;
      size += static_cast<int>(pin.components.size());
    }
    im.pins.push_back(pin);
  }
  for (const SpinDriveSpec& ds : spec.drives) {
    Impl::Drive d;
    d.node = ResolveNode(ds.at);
    d.spec = ds;
    d.lambda = size++;
    im.drives.push_back(std::move(d));
  }
  for (size_t i = 0; i < im.drives.size(); ++i) {
    const double rate0 = spec.initial.spin_rate_rad_s + spec.initial.angular_velocity_x_rad_s;
    const double drive0 = DriveRate(i, 0.0);
    if (std::abs(drive0 - rate0) > 1e-9 * std::max(1.0, std::abs(drive0)))
      throw std::invalid_argument("key 'spin_drive[" + std::to_string(i) + "].spin_rate': its rate at t = 0 (" + std::to_string(drive0) +
                                  " rad/s) differs from the initial spin rate (" + std::to_string(rate0) +
                                  " rad/s); set initial.spin_rate to match");
  }
  size_ = size;
  for (auto& load : BuildLoads(spec, *this)) im.loads.push_back({std::move(load), {}});
  for (auto& load : extra_loads) im.loads.push_back({std::move(load), {}});
  for (const auto& slot : im.loads) {
    if (slot.load->Nodes().size() > static_cast<size_t>(kMaxLoadNodes))
      throw std::invalid_argument(slot.load->Name() + " acts on " + std::to_string(slot.load->Nodes().size()) +
                                  " nodes; a load may act on at most " + std::to_string(kMaxLoadNodes));
    for (int n : slot.load->Nodes())
      if (n < 0 || n >= node_count_) throw std::invalid_argument(slot.load->Name() + " refers to node " + std::to_string(n) + ", outside the model");
  }

  // Spin reference: explicit (by node or x), else the first drive on the reference part,
  // else that part's rear node.
  const std::string& reference_part =
      spec.run.spin_reference_part.empty() ? spec.parts.front().name : spec.run.spin_reference_part;
  if (spec.run.spin_reference_node || spec.run.spin_reference_x_m) {
    spin_reference_node_ = ResolveNode(NodeRef{reference_part,
                                               spec.run.spin_reference_x_m ? std::nullopt : spec.run.spin_reference_node,
                                               spec.run.spin_reference_x_m});
  } else {
    const auto drive = std::find_if(spec.drives.begin(), spec.drives.end(), [&](const SpinDriveSpec& d) {
      return d.at.part == reference_part || (d.at.part.empty() && spec.parts.size() == 1);
    });
    spin_reference_node_ = drive != spec.drives.end()
                               ? im.drives[static_cast<size_t>(drive - spec.drives.begin())].node
                               : ResolveNode(NodeRef{reference_part, 0, std::nullopt});
  }

  kinds_.assign(static_cast<size_t>(size_), ComponentKind::kMultiplier);
  for (int n = 0; n < node_count_; ++n) {
    for (int k = 0; k < 3; ++k) {
      kinds_[static_cast<size_t>(Row(n, off::kPosition, k))] = ComponentKind::kPosition;
      kinds_[static_cast<size_t>(Row(n, off::kVelocity, k))] = ComponentKind::kVelocity;
      kinds_[static_cast<size_t>(Row(n, off::kAngularVelocity, k))] = ComponentKind::kAngularVelocity;
    }
    for (int k = 0; k < 4; ++k) kinds_[static_cast<size_t>(Row(n, off::kOrientation, k))] = ComponentKind::kOrientation;
  }

  // Sparsity pattern: node blocks, element blocks, supports.
  PatternBuilder pb(size_);
  auto rows_of = [](int n, int block, int count) {
    std::vector<Index> r;
    for (int k = 0; k < count; ++k) r.push_back(Row(n, block, k));
    return r;
  };
  for (int n = 0; n < node_count_; ++n) {
    for (int k = 0; k < 3; ++k) {
      pb.Add(Row(n, off::kPosition, k), Row(n, off::kPosition, k));
      pb.Add(Row(n, off::kPosition, k), Row(n, off::kVelocity, k));
      pb.Add(Row(n, off::kVelocity, k), Row(n, off::kVelocity, k));
    }
    pb.AddBlock(rows_of(n, off::kOrientation, 4), rows_of(n, off::kOrientation, 4));
    pb.AddBlock(rows_of(n, off::kOrientation, 4), rows_of(n, off::kAngularVelocity, 3));
    pb.AddBlock(rows_of(n, off::kAngularVelocity, 3), rows_of(n, off::kAngularVelocity, 3));
  }
  std::vector<std::vector<Index>> elem_rows, elem_cols, elem_rate_cols;
  for (size_t p = 0; p < parts_.size(); ++p) {
    const PartMesh& mesh = parts_[p];
    for (int e = 0; e < mesh.ElementCount(); ++e) {
      const int a = GlobalNode(static_cast<int>(p), e), b = a + 1;
      if (mesh.damping.stiffness_proportional_s > 0.0) im.any_stiffness_damping = true;
      std::vector<Index> rows, cols, rcols;
      for (int n : {a, b})
        for (Index r : rows_of(n, off::kVelocity, 3)) rows.push_back(r);
      for (int n : {a, b})
        for (Index r : rows_of(n, off::kAngularVelocity, 3)) rows.push_back(r);
      for (int n : {a, b})
        for (Index c : rows_of(n, off::kPosition, 3)) cols.push_back(c);
      for (int n : {a, b})
        for (Index c : rows_of(n, off::kOrientation, 4)) cols.push_back(c);
      for (int n : {a, b})
        for (Index c : rows_of(n, off::kVelocity, 3)) rcols.push_back(c);
      for (int n : {a, b})
        for (Index c : rows_of(n, off::kAngularVelocity, 3)) rcols.push_back(c);
      pb.AddBlock(rows, cols);
      if (mesh.damping.stiffness_proportional_s > 0.0) pb.AddBlock(rows, rcols);
      im.elements.push_back({&mesh.elements[static_cast<size_t>(e)], a, b, {}, {}});
      elem_rows.push_back(rows);
      elem_cols.push_back(cols);
      elem_rate_cols.push_back(mesh.damping.stiffness_proportional_s > 0.0 ? rcols : std::vector<Index>{});
    }
  }
  for (auto& pin : im.pins) {
    for (size_t j = 0; j < pin.components.size(); ++j) {
      const int k = pin.components[j];
      const Index p = Row(pin.node, off::kPosition, k), v = Row(pin.node, off::kVelocity, k);
      if (pin.constraint) {
        const Index lam = pin.lambda0 + static_cast<Index>(j), mu = pin.mu0 + static_cast<Index>(j);
        pb.Add(p, mu);
        pb.Add(v, lam);
        pb.Add(lam, v);
        pb.Add(mu, p);
      } else {
        pb.Add(v, p);
      }
    }
  }
  auto load_rows_cols = [&](const Load& load, std::vector<Index>& rows, std::vector<Index>& cols) {
    rows.clear();
    cols.clear();
    for (int n : load.Nodes()) {
      for (Index r : rows_of(n, off::kVelocity, 3)) rows.push_back(r);
      for (Index r : rows_of(n, off::kAngularVelocity, 3)) rows.push_back(r);
      for (Index c : rows_of(n, 0, kNodeStateSize)) cols.push_back(c);
    }
  };
  std::vector<Index> load_rows, load_cols;
  for (const auto& slot : im.loads)
    if (!slot.load->ConstantInState()) {
      load_rows_cols(*slot.load, load_rows, load_cols);
      pb.AddBlock(load_rows, load_cols);
    }
  for (auto& d : im.drives) {
    const auto wr = rows_of(d.node, off::kAngularVelocity, 3), qr = rows_of(d.node, off::kOrientation, 4);
    pb.AddBlock(wr, qr);
    for (Index r : wr) pb.Add(r, d.lambda);
    for (Index c : qr) pb.Add(d.lambda, c);
    for (Index c : wr) pb.Add(d.lambda, c);
  }
  pattern_ = pb.Build();

  // Scatter maps, built once.
  im.node_scatter.resize(static_cast<size_t>(node_count_));
  for (int n = 0; n < node_count_; ++n) {
    auto& s = im.node_scatter[static_cast<size_t>(n)];
    for (int k = 0; k < 3; ++k) {
      s.pp[k] = pattern_.At(Row(n, off::kPosition, k), Row(n, off::kPosition, k));
      s.pv[k] = pattern_.At(Row(n, off::kPosition, k), Row(n, off::kVelocity, k));
      s.vv[k] = pattern_.At(Row(n, off::kVelocity, k), Row(n, off::kVelocity, k));
    }
    s.qq = BlockScatter(pattern_, rows_of(n, off::kOrientation, 4), rows_of(n, off::kOrientation, 4));
    s.qw = BlockScatter(pattern_, rows_of(n, off::kOrientation, 4), rows_of(n, off::kAngularVelocity, 3));
    s.ww = BlockScatter(pattern_, rows_of(n, off::kAngularVelocity, 3), rows_of(n, off::kAngularVelocity, 3));
  }
  for (size_t e = 0; e < im.elements.size(); ++e) {
    im.elements[e].state_scatter = BlockScatter(pattern_, elem_rows[e], elem_cols[e]);
    if (!elem_rate_cols[e].empty()) im.elements[e].rate_scatter = BlockScatter(pattern_, elem_rows[e], elem_rate_cols[e]);
  }
  for (auto& pin : im.pins)
    for (size_t j = 0; j < pin.components.size(); ++j) {
      const int k = pin.components[j];
      const Index p = Row(pin.node, off::kPosition, k), v = Row(pin.node, off::kVelocity, k);
      if (pin.constraint) {
        const Index lam = pin.lambda0 + static_cast<Index>(j), mu = pin.mu0 + static_cast<Index>(j);
        pin.nz_p_mu.push_back(pattern_.At(p, mu));
        pin.nz_v_lambda.push_back(pattern_.At(v, lam));
        pin.nz_lambda_v.push_back(pattern_.At(lam, v));
        pin.nz_mu_p.push_back(pattern_.At(mu, p));
      } else {
        pin.nz_vp.push_back(pattern_.At(v, p));
        pin.nz_vv.push_back(pattern_.At(v, v));
      }
    }
  for (auto& slot : im.loads)
    if (!slot.load->ConstantInState()) {
      load_rows_cols(*slot.load, load_rows, load_cols);
      slot.scatter = BlockScatter(pattern_, load_rows, load_cols);
    }
  for (auto& d : im.drives) {
    const auto wr = rows_of(d.node, off::kAngularVelocity, 3), qr = rows_of(d.node, off::kOrientation, 4);
    d.w_q = BlockScatter(pattern_, wr, qr);
    for (int k = 0; k < 3; ++k) d.w_lambda[k] = pattern_.At(wr[static_cast<size_t>(k)], d.lambda);
    std::vector<Index> cols = qr;
    cols.insert(cols.end(), wr.begin(), wr.end());
    const std::vector<Index> lam_row{static_cast<Index>(d.lambda)};
    d.lambda_qw = BlockScatter(pattern_, lam_row, cols);
  }
}

std::string ShotModel::NodeLabel(int g) const {
  const int part = PartOfNode(g);
  return parts_[static_cast<size_t>(part)].name + ".node[" + std::to_string(g - part_first_node_[static_cast<size_t>(part)]) + "]";
}

std::string ShotModel::ComponentName(int i) const {
  if (i < kNodeStateSize * node_count_) {
    static const char* kNames[kNodeStateSize] = {"px", "py", "pz", "vx", "vy", "vz", "qw",
                                                 "qx", "qy", "qz", "wx", "wy", "wz"};
    return NodeLabel(i / kNodeStateSize) + "." + kNames[i % kNodeStateSize];
  }
  return "multiplier[" + std::to_string(i - kNodeStateSize * node_count_) + "]";
}

namespace {

ElementState GatherState(std::span<const double> y, int a, int b) {
  ElementState s;
  const double* ya = y.data() + kNodeStateSize * a;
  const double* yb = y.data() + kNodeStateSize * b;
  for (int k = 0; k < 3; ++k) {
    s(k) = ya[off::kPosition + k];
    s(3 + k) = yb[off::kPosition + k];
  }
  for (int k = 0; k < 4; ++k) {
    s(6 + k) = ya[off::kOrientation + k];
    s(10 + k) = yb[off::kOrientation + k];
  }
  return s;
}

ElementRates GatherRates(std::span<const double> y, int a, int b) {
  ElementRates r;
  const double* ya = y.data() + kNodeStateSize * a;
  const double* yb = y.data() + kNodeStateSize * b;
  for (int k = 0; k < 3; ++k) {
    r(k) = ya[off::kVelocity + k];
    r(3 + k) = yb[off::kVelocity + k];
    r(6 + k) = ya[off::kAngularVelocity + k];
    r(9 + k) = yb[off::kAngularVelocity + k];
  }
  return r;
}

Vec3<double> Get3(std::span<const double> y, int node, int block) {
  const double* p = y.data() + kNodeStateSize * node + block;
  return {p[0], p[1], p[2]};
}
Quat<double> GetQ(std::span<const double> y, int node) {
  const double* p = y.data() + kNodeStateSize * node + off::kOrientation;
  return {p[0], p[1], p[2], p[3]};
}

NodeKinematics<double> GatherNode(std::span<const double> y, int node) {
  return {Get3(y, node, off::kPosition), Get3(y, node, off::kVelocity), GetQ(y, node), Get3(y, node, off::kAngularVelocity)};
}

}  // namespace

size_t ShotModel::LoadCount() const { return impl_->loads.size(); }
const Load& ShotModel::LoadAt(size_t i) const { return *impl_->loads[i].load; }

void ShotModel::GatherLoadState(const Load& load, std::span<const double> y, std::span<NodeKinematics<double>> x) const {
  const auto nodes = load.Nodes();
  for (size_t k = 0; k < nodes.size(); ++k) x[k] = GatherNode(y, nodes[k]);
}

EvalStatus ShotModel::DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                                 std::span<double> r) const {
  const Impl& im = *impl_;
  std::fill(r.begin(), r.end(), 0.0);
  for (int n = 0; n < node_count_; ++n) {
    const size_t un = static_cast<size_t>(n);
    double* rn = r.data() + kNodeStateSize * n;
    const Vec3<double> v = Get3(y, n, off::kVelocity), w = Get3(y, n, off::kAngularVelocity);
    const Vec3<double> pd = Get3(yp, n, off::kPosition), vd = Get3(yp, n, off::kVelocity);
    const Vec3<double> wd = Get3(yp, n, off::kAngularVelocity);
    const Quat<double> q = GetQ(y, n), qd = GetQ(yp, n);
    const double m = im.mass[un];
    const Vec3<double>& inertia = im.inertia[un];
    const Vec3<double> jw = inertia.cwiseProduct(w);
    const Vec3<double> rp = pd - v;
    const Vec3<double> rv = m * vd + im.c_lin[un] * m * v;
    const Quat<double> rq = qd - 0.5 * QuatRateMatrix<double>(q) * w - kQuatNormGain * (1.0 - q.squaredNorm()) * q;
    // Euler's equations in local principal axes (eq. 5): I ω' + ω × I ω (+ nodal damping);
    // gyro_factor is 1 except in a test-only variant.
    const Vec3<double> rw = inertia.cwiseProduct(wd) + im.gyro_factor * w.cross(jw) + im.c_ang[un] * jw;
    for (int k = 0; k < 3; ++k) {
      rn[off::kPosition + k] = rp(k);
      rn[off::kVelocity + k] = rv(k);
      rn[off::kAngularVelocity + k] = rw(k);
    }
    for (int k = 0; k < 4; ++k) rn[off::kOrientation + k] = rq(k);
  }
  ElementLoads loads;
  for (const auto& e : im.elements) {
    const ElementState ys = GatherState(y, e.node_a, e.node_b);
    const ElementRates rates = im.any_stiffness_damping ? GatherRates(y, e.node_a, e.node_b) : ElementRates::Zero();
    ElementLoadsEval(*e.data, ys, rates, loads);
    double* ra = r.data() + kNodeStateSize * e.node_a;
    double* rb = r.data() + kNodeStateSize * e.node_b;
    for (int k = 0; k < 3; ++k) {
      ra[off::kVelocity + k] -= loads(k);
      rb[off::kVelocity + k] -= loads(3 + k);
      ra[off::kAngularVelocity + k] -= loads(6 + k);
      rb[off::kAngularVelocity + k] -= loads(9 + k);
    }
  }
  for (const auto& pin : im.pins) {
    double* rn = r.data() + kNodeStateSize * pin.node;
    const Vec3<double> p = Get3(y, pin.node, off::kPosition), v = Get3(y, pin.node, off::kVelocity);
    for (size_t j = 0; j < pin.components.size(); ++j) {
      const int k = pin.components[j];
      if (pin.constraint) {
        const size_t lam = static_cast<size_t>(pin.lambda0) + j, mu = static_cast<size_t>(pin.mu0) + j;
        rn[off::kPosition + k] += y[mu];
        rn[off::kVelocity + k] -= y[lam];
        r[lam] = v(k);                       // velocity-level constraint (index 2)
        r[mu] = p(k) - pin.target(k);        // position-level constraint (GGL stabilisation)
      } else {
        rn[off::kVelocity + k] += pin.stiffness * (p(k) - pin.target(k)) + pin.damping * v(k);
      }
    }
  }
  for (size_t i = 0; i < im.drives.size(); ++i) {
    const auto& d = im.drives[i];
    double* rn = r.data() + kNodeStateSize * d.node;
    const Vec3<double> a = BoreAxisInLocal<double>(GetQ(y, d.node));
    const Vec3<double> w = Get3(y, d.node, off::kAngularVelocity);
    const double lam = y[static_cast<size_t>(d.lambda)];
    for (int k = 0; k < 3; ++k) rn[off::kAngularVelocity + k] -= lam * a(k);  // torque λ about x_G
    r[static_cast<size_t>(d.lambda)] = a.dot(w) - DriveRate(i, t);
  }
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  std::array<NodeWrench<double>, kMaxLoadNodes> w;
  for (const auto& slot : im.loads) {
    const auto nodes = slot.load->Nodes();
    const size_t k_nodes = nodes.size();
    GatherLoadState(*slot.load, y, std::span(x.data(), k_nodes));
    slot.load->Evaluate(t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), std::span(w.data(), k_nodes));
    for (size_t k = 0; k < k_nodes; ++k) {
      double* rn = r.data() + kNodeStateSize * nodes[k];
      for (int c = 0; c < 3; ++c) {
        rn[off::kVelocity + c] -= w[k].f_G(c);
        rn[off::kAngularVelocity + c] -= w[k].m_L(c);
      }
    }
  }
  for (double v : r)
    if (!std::isfinite(v)) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

EvalStatus ShotModel::DoJacobian(double t, std::span<const double> y, std::span<const double> /*yp*/, double cj,
                                 std::span<double> values) const {
  const Impl& im = *impl_;
  std::fill(values.begin(), values.end(), 0.0);
  auto at = [&](Index k) -> double& { return values[static_cast<size_t>(k)]; };
  for (int n = 0; n < node_count_; ++n) {
    const size_t un = static_cast<size_t>(n);
    const auto& s = im.node_scatter[un];
    const Vec3<double> w = Get3(y, n, off::kAngularVelocity);
    const Quat<double> q = GetQ(y, n);
    const double m = im.mass[un];
    const Vec3<double>& inertia = im.inertia[un];
    for (int k = 0; k < 3; ++k) {
      at(s.pp[k]) += cj;
      at(s.pv[k]) += -1.0;
      at(s.vv[k]) += cj * m + im.c_lin[un] * m;
    }
    // ∂/∂q of −α (1 − |q|²) q = −α [(1 − |q|²) I − 2 q qᵀ].
    const Eigen::Matrix4d dq = cj * Eigen::Matrix4d::Identity() - 0.5 * QuatRightPureMatrix<double>(w) -
                               kQuatNormGain * ((1.0 - q.squaredNorm()) * Eigen::Matrix4d::Identity() - 2.0 * q * q.transpose());
    const Eigen::Matrix<double, 4, 3> dqw = -0.5 * QuatRateMatrix<double>(q);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) at(s.qq(i, j)) += dq(i, j);
      for (int j = 0; j < 3; ++j) at(s.qw(i, j)) += dqw(i, j);
    }
    // ∂(ω × Iω)/∂ω = [ω]× I − [Iω]×.
    const Mat3<double> i_mat = inertia.asDiagonal();
    const Mat3<double> dww = (cj + im.c_ang[un]) * i_mat +
                             im.gyro_factor * (Skew<double>(w) * i_mat - Skew<double>(Vec3<double>(inertia.cwiseProduct(w))));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) at(s.ww(i, j)) += dww(i, j);
  }
  ElementLoads loads;
  ElementLoadJacobian jy;
  ElementLoadRateJacobian jr;
  for (const auto& e : im.elements) {
    const ElementState ys = GatherState(y, e.node_a, e.node_b);
    const bool damped = e.rate_scatter.RowCount() > 0;
    const ElementRates rates = damped ? GatherRates(y, e.node_a, e.node_b) : ElementRates::Zero();
    ElementLoadsAndJacobian(*e.data, ys, rates, loads, jy, jr);
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < kElementStateSize; ++j) at(e.state_scatter(i, j)) -= jy(i, j);
      if (damped)
        for (int j = 0; j < 12; ++j) at(e.rate_scatter(i, j)) -= jr(i, j);
    }
  }
  for (const auto& pin : im.pins)
    for (size_t j = 0; j < pin.components.size(); ++j) {
      if (pin.constraint) {
        at(pin.nz_p_mu[j]) += 1.0;
        at(pin.nz_v_lambda[j]) += -1.0;
        at(pin.nz_lambda_v[j]) += 1.0;
        at(pin.nz_mu_p[j]) += 1.0;
      } else {
        at(pin.nz_vp[j]) += pin.stiffness;
        at(pin.nz_vv[j]) += pin.damping;
      }
    }
  for (const auto& d : im.drives) {
    const Quat<double> q = GetQ(y, d.node);
    const Vec3<double> w = Get3(y, d.node, off::kAngularVelocity);
    const Vec3<double> a = BoreAxisInLocal<double>(q);
    const Eigen::Matrix<double, 3, 4> da = BoreAxisInLocalJacobian(q);
    const double lam = y[static_cast<size_t>(d.lambda)];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 4; ++j) at(d.w_q(i, j)) -= lam * da(i, j);
      at(d.w_lambda[i]) -= a(i);
    }
    const Eigen::Matrix<double, 1, 4> dc_dq = w.transpose() * da;
    for (int j = 0; j < 4; ++j) at(d.lambda_qw(0, j)) += dc_dq(j);
    for (int j = 0; j < 3; ++j) at(d.lambda_qw(0, 4 + j)) += a(j);
  }
  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  Eigen::Matrix<double, 6 * kMaxLoadNodes, kLoadStateSize * kMaxLoadNodes> jac_storage;
  for (const auto& slot : im.loads) {
    if (slot.load->ConstantInState()) continue;
    const size_t k_nodes = slot.load->Nodes().size();
    const auto rows = static_cast<Eigen::Index>(6 * k_nodes), cols = static_cast<Eigen::Index>(kLoadStateSize * k_nodes);
    GatherLoadState(*slot.load, y, std::span(x.data(), k_nodes));
    auto jac = jac_storage.topLeftCorner(rows, cols);
    jac.setZero();
    slot.load->Jacobian(t, std::span<const NodeKinematics<double>>(x.data(), k_nodes), jac);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) at(slot.scatter(static_cast<int>(i), static_cast<int>(j))) -= jac(i, j);
  }
  for (double v : values)
    if (!std::isfinite(v)) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

bool ShotModel::RateDiagonal(std::span<double> d) const {
  // F is linear in y' with ∂F/∂y' = diag(1, m, 1, I) per node and 0 on multipliers.
  std::fill(d.begin(), d.end(), 0.0);
  for (int n = 0; n < node_count_; ++n) {
    const size_t un = static_cast<size_t>(n);
    for (int k = 0; k < kNodeStateSize; ++k) {
      double diag = 1.0;
      if (k >= off::kVelocity && k < off::kOrientation) diag = impl_->mass[un];
      if (k >= off::kAngularVelocity) diag = impl_->inertia[un](k - off::kAngularVelocity);
      d[static_cast<size_t>(kNodeStateSize * n + k)] = diag;
    }
  }
  return true;
}

Vec3<double> ShotModel::SeatingShift(double t0) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (const auto& slot : impl_->loads) {
    const auto* band = dynamic_cast<const BandContact*>(slot.load.get());
    if (band == nullptr || band->Params().clearance_m > 0.0) continue;
    const MaterialPoint& mp = band->Params().point;
    const Vec3<double> c =
        MaterialPointKinematics<double>(mp, ReferenceKinematics(mp.nodes[0]), ReferenceKinematics(mp.nodes[1])).r_G;
    sum += c.tail<2>() - bore_->Centreline(t0, c(0)).centre_m;
    ++count;
  }
  if (count == 0) return Vec3<double>::Zero();
  return {0.0, -sum(0) / count, -sum(1) / count};
}

void ShotModel::InitialState(double t0, std::span<double> y0, std::span<double> yp0) const {
  const Impl& im = *impl_;
  std::fill(y0.begin(), y0.end(), 0.0);
  std::fill(yp0.begin(), yp0.end(), 0.0);
  // Rigid-body initial motion: spin Ω about x_G through the bore axis (paper §3: each
  // node's transverse velocity is the spin times its offset), plus a uniform
  // velocity and an angular velocity ω0 about the centre of gravity.
  Vec3<double> cg = Vec3<double>::Zero();
  double mass = 0.0;
  for (int n = 0; n < node_count_; ++n) {
    cg += im.mass[static_cast<size_t>(n)] * Node(n).p0_GN_G;
    mass += im.mass[static_cast<size_t>(n)];
  }
  cg /= mass;
  const Vec3<double> spin(initial_.spin_rate_rad_s, 0, 0);
  const Vec3<double> w0(initial_.angular_velocity_x_rad_s, initial_.angular_velocity_y_rad_s,
                        initial_.angular_velocity_z_rad_s);
  const Vec3<double> v0(initial_.velocity_x_m_s, initial_.velocity_y_m_s, initial_.velocity_z_m_s);
  const Vec3<double> seat = initial_.seated ? SeatingShift(t0) : Vec3<double>::Zero();
  for (int n = 0; n < node_count_; ++n) {
    const MeshNode& node = Node(n);
    double* yn = y0.data() + kNodeStateSize * n;
    const Vec3<double> p = node.p0_GN_G + seat;
    const Vec3<double> v = v0 + spin.cross(Vec3<double>(0, p(1), p(2))) + w0.cross(p - cg);
    const Vec3<double> w_l = QuatToMatrix<double>(node.q0_GL).transpose() * (spin + w0);
    for (int k = 0; k < 3; ++k) {
      yn[off::kPosition + k] = p(k);
      yn[off::kVelocity + k] = v(k);
      yn[off::kAngularVelocity + k] = w_l(k);
    }
    for (int k = 0; k < 4; ++k) yn[off::kOrientation + k] = node.q0_GL(k);
  }
  // Consistent y' for the differential components: F is linear in y' with a
  // diagonal ∂F/∂y' (1, m, 1, I), so y' = −F(y, 0) / diag. Multipliers are left
  // at zero for the solver's initial-condition computation.
  std::vector<double> r(static_cast<size_t>(size_)), diag(static_cast<size_t>(size_));
  (void)Residual(t0, y0, yp0, r);
  RateDiagonal(diag);
  for (size_t i = 0; i < static_cast<size_t>(kNodeStateSize * node_count_); ++i) yp0[i] = -r[i] / diag[i];
}

double ShotModel::PotentialEnergy(std::span<const double> y) const {
  const Impl& im = *impl_;
  double u = 0.0;
  for (const auto& e : im.elements) u += ElementStrainEnergy(*e.data, GatherState(y, e.node_a, e.node_b));
  for (const auto& pin : im.pins)
    if (!pin.constraint) {
      const Vec3<double> p = Get3(y, pin.node, off::kPosition);
      for (int k : pin.components) u += 0.5 * pin.stiffness * (p(k) - pin.target(k)) * (p(k) - pin.target(k));
    }
  return u;
}

double ShotModel::LoadPotential(std::span<const double> y) const {
  double u = 0.0;
  for (const auto& slot : impl_->loads) {
    const auto* force = dynamic_cast<const ConstantNodalForce*>(slot.load.get());
    if (force != nullptr) u -= force->Force_G().dot(Get3(y, force->Nodes()[0], off::kPosition));
  }
  return u;
}

std::vector<ShotModel::SupportForce> ShotModel::SupportForces() const {
  std::vector<SupportForce> out;
  for (const auto& pin : impl_->pins)
    for (size_t j = 0; j < pin.components.size(); ++j) {
      SupportForce f;
      f.node = pin.node;
      f.component = pin.components[j];
      if (pin.constraint) {
        f.kind = SupportForce::Kind::kPinMultiplier;
        f.multiplier = pin.lambda0 + static_cast<int>(j);
      } else {
        f.kind = SupportForce::Kind::kPinDamper;
        f.damping_n_s_m = pin.damping;
      }
      out.push_back(f);
    }
  for (const auto& d : impl_->drives) {
    SupportForce f;
    f.kind = SupportForce::Kind::kDriveMultiplier;
    f.node = d.node;
    f.multiplier = d.lambda;
    out.push_back(f);
  }
  return out;
}

}  // namespace shotdyn
