// ShotModel, a table of contents: the model is its mesh and an Assembler over the
// contributions BuildShotModel made (models/shot/shot_model_builder.cpp), each kind in its
// own file:
//   node_inertia.*       every node's kinematic and Euler rows
//   beam_contribution.*  the co-rotational beam elements
//   pin.*, spin_drive.*  the supports and drives with their multipliers
//   load_contribution.*  every Load (models/loads/load.h) through one adapter
//   constant_force_contribution.*  a constant nodal force (a node's weight) without one
//   assembler.*          the pattern and scatter maps, built once; F and J by list order
// What stays here: the state's kinds and names, the initial state, and the queries.
#include "models/shot/shot_model.h"

#include <algorithm>

#include "models/contact/band_contact.h"
#include "models/coupling/band_barrel_contact.h"
#include "models/coupling/moving_station.h"
#include "models/loads/nodal_force.h"
#include "models/shot/load_contribution.h"
#include "models/shot/pin.h"
#include "models/shot/spin_drive.h"
#include "models/shot/state_access.h"

namespace shotdyn {
namespace {

namespace off = node_offset;

std::vector<ComponentKind> StateKinds(int size, int node_count) {
  std::vector<ComponentKind> kinds(static_cast<size_t>(size), ComponentKind::kMultiplier);
  for (int n = 0; n < node_count; ++n) {
    for (int k = 0; k < 3; ++k) {
      kinds[static_cast<size_t>(StateRow(n, off::kPosition, k))] = ComponentKind::kPosition;
      kinds[static_cast<size_t>(StateRow(n, off::kVelocity, k))] = ComponentKind::kVelocity;
      kinds[static_cast<size_t>(StateRow(n, off::kAngularVelocity, k))] = ComponentKind::kAngularVelocity;
    }
    for (int k = 0; k < 4; ++k) kinds[static_cast<size_t>(StateRow(n, off::kOrientation, k))] = ComponentKind::kOrientation;
  }
  return kinds;
}

}  // namespace

ShotModel::ShotModel(ShotModelContents c)
    : mesh_(std::move(c.mesh)),
      assembler_(c.size, std::move(c.contributions)),
      kinds_(StateKinds(c.size, mesh_.StateNodeCount())),
      views_(std::move(c.views)),
      spin_reference_node_(c.spin_reference_node),
      initial_(c.initial),
      barrel_y0_(std::move(c.barrel_y0)) {}

ShotModel::ShotModel(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads)
    : ShotModel(BuildShotModel(spec, std::move(extra_loads))) {}

ShotModel::~ShotModel() = default;

double ShotModel::DriveRate(size_t i, double t) const { return views_.drives[i]->Rate(t); }

std::string ShotModel::ComponentName(int i) const {
  if (i < kNodeStateSize * mesh_.StateNodeCount()) {
    static const char* kNames[kNodeStateSize] = {"px", "py", "pz", "vx", "vy", "vz", "qw",
                                                 "qx", "qy", "qz", "wx", "wy", "wz"};
    return NodeLabel(i / kNodeStateSize) + "." + kNames[i % kNodeStateSize];
  }
  return "multiplier[" + std::to_string(i - kNodeStateSize * mesh_.StateNodeCount()) + "]";
}

void ShotModel::GatherLoadState(const Load& load, std::span<const double> y, std::span<NodeKinematics<double>> x) const {
  GatherLoadNodes(load, y, x);
}

EvalStatus ShotModel::DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                                 std::span<double> r) const {
  return assembler_.Residual(t, y, yp, r);
}

EvalStatus ShotModel::DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                                 std::span<double> values) const {
  return assembler_.Jacobian(t, y, yp, cj, values);
}

bool ShotModel::RateDiagonal(std::span<double> d) const {
  // F is linear in y' with ∂F/∂y' = diag(1, m, 1, I) per node and 0 on multipliers.
  std::fill(d.begin(), d.end(), 0.0);
  for (int n = 0; n < mesh_.StateNodeCount(); ++n) {
    const MeshNode& node = Node(n);
    for (int k = 0; k < kNodeStateSize; ++k) {
      double diag = 1.0;
      if (k >= off::kVelocity && k < off::kOrientation) diag = node.mass_kg;
      if (k >= off::kAngularVelocity) diag = node.inertia_L_kg_m2(k - off::kAngularVelocity);
      d[static_cast<size_t>(kNodeStateSize * n + k)] = diag;
    }
  }
  return true;
}

Vec3<double> ShotModel::SeatingShift(double t0) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (const BandContact* band : views_.bands) {
    if (band->Params().clearance_m > 0.0) continue;
    const MaterialPoint& mp = band->Params().point;
    const Vec3<double> c =
        MaterialPointKinematics<double>(mp, ReferenceKinematics(mp.nodes[0]), ReferenceKinematics(mp.nodes[1])).r_G;
    sum += c.tail<2>() - GetBore()->Centreline(t0, c(0)).centre_m;
    ++count;
  }
  // Bands on a barrel: against its initial (drooped) centreline at the band's x.
  if (!views_.barrel_bands.empty()) {
    std::vector<double> y(static_cast<size_t>(Size()), 0.0);
    std::copy(barrel_y0_.begin(), barrel_y0_.end(), y.begin() + kNodeStateSize * NodeCount());
    for (const BandBarrelContact* band : views_.barrel_bands) {
      if (band->Params().clearance_m > 0.0) continue;
      const MaterialPoint& mp = band->Params().point;
      const Vec3<double> c =
          MaterialPointKinematics<double>(mp, ReferenceKinematics(mp.nodes[0]), ReferenceKinematics(mp.nodes[1])).r_G;
      const BeamPath& path = band->Barrel();
      const auto& ends = path.Nodes(path.FindElement(y, c(0)));
      const BeamStation<double> st = BeamStationAt<double>(GatherNode(y, ends[0]), GatherNode(y, ends[1]), c(0));
      sum += c.tail<2>() - st.r_G.tail<2>();
      ++count;
    }
  }
  if (count == 0) return Vec3<double>::Zero();
  return {0.0, -sum(0) / count, -sum(1) / count};
}

void ShotModel::InitialState(double t0, std::span<double> y0, std::span<double> yp0) const {
  std::fill(y0.begin(), y0.end(), 0.0);
  std::fill(yp0.begin(), yp0.end(), 0.0);
  // Rigid-body initial motion: spin Ω about x_G through the bore axis (paper §3: each
  // node's transverse velocity is the spin times its offset), plus a uniform
  // velocity and an angular velocity ω0 about the centre of gravity.
  Vec3<double> cg = Vec3<double>::Zero();
  double mass = 0.0;
  for (int n = 0; n < NodeCount(); ++n) {
    cg += Node(n).mass_kg * Node(n).p0_GN_G;
    mass += Node(n).mass_kg;
  }
  cg /= mass;
  const Vec3<double> spin(initial_.spin_rate_rad_s, 0, 0);
  const Vec3<double> w0(initial_.angular_velocity_x_rad_s, initial_.angular_velocity_y_rad_s,
                        initial_.angular_velocity_z_rad_s);
  const Vec3<double> v0(initial_.velocity_x_m_s, initial_.velocity_y_m_s, initial_.velocity_z_m_s);
  const Vec3<double> seat = initial_.seated ? SeatingShift(t0) : Vec3<double>::Zero();
  for (int n = 0; n < NodeCount(); ++n) {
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
  // The barrel (after the shot's nodes) starts at rest in its static droop.
  std::copy(barrel_y0_.begin(), barrel_y0_.end(), y0.begin() + kNodeStateSize * NodeCount());
  // Consistent y' for the differential components: F is linear in y' with a
  // diagonal ∂F/∂y' (1, m, 1, I), so y' = −F(y, 0) / diag. Multipliers are left
  // at zero for the solver's initial-condition computation.
  std::vector<double> r(static_cast<size_t>(Size())), diag(static_cast<size_t>(Size()));
  (void)Residual(t0, y0, yp0, r);
  RateDiagonal(diag);
  for (size_t i = 0; i < static_cast<size_t>(kNodeStateSize * mesh_.StateNodeCount()); ++i) yp0[i] = -r[i] / diag[i];
}

double ShotModel::PotentialEnergy(std::span<const double> y) const {
  double u = 0.0;
  for (size_t i = 0; i < assembler_.ContributionCount(); ++i) assembler_.ContributionAt(i).AddStoredEnergy(y, u);
  return u;
}

double ShotModel::LoadPotential(std::span<const double> y) const {
  double u = 0.0;
  for (const ConstantNodalForce* force : views_.constant_forces)
    u -= force->Force_G().dot(NodeVec3(y, force->Nodes()[0], off::kPosition));
  return u;
}

std::vector<ShotModel::SupportForce> ShotModel::SupportForces() const {
  std::vector<SupportForce> out;
  for (const Pin* pin : views_.pins) {
    const PinData& d = pin->Data();
    for (size_t j = 0; j < d.components.size(); ++j) {
      SupportForce f;
      f.node = d.node;
      f.component = d.components[j];
      if (d.constraint) {
        f.kind = SupportForce::Kind::kPinMultiplier;
        f.multiplier = d.lambda0 + static_cast<int>(j);
      } else {
        f.kind = SupportForce::Kind::kPinDamper;
        f.damping_n_s_m = d.damping_n_s_m;
      }
      out.push_back(f);
    }
  }
  for (const SpinDrive* d : views_.drives) {
    SupportForce f;
    f.kind = SupportForce::Kind::kDriveMultiplier;
    f.node = d->Node();
    f.multiplier = d->Multiplier();
    out.push_back(f);
  }
  return out;
}

}  // namespace shotdyn
