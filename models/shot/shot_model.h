#pragma once
// ShotModel: the immutable assembled model of a shot (its parts, supports, drives and
// loads) and its residual DAE F(t, y, y') = 0 on a fixed sparse pattern: an Assembler
// (models/shot/assembler.h) over the contributions BuildShotModel resolved and checked
// (models/shot/shot_model_builder.h), on the ShotMesh they were built on.
//
// State per node N (13 values, docs/theory.md §2):
//   p_GN_G (3)  position in gun axes G                       residual  p' − v (+ μ for pins)
//   v_GN_G (3)  velocity in G                                residual  m v' + c m v − F_G (− λ)
//   q_GL   (4)  orientation of the node's principal axes     residual  q' − ½ q ⊗ (0, ω) − α (1 − |q|²) q
//   w_GN_L (3)  angular velocity in the node's local axes L  residual  I ω' + ω × I ω + c I ω − M_L (eq. 5, 7–9)
// followed by constraint multipliers (algebraic): pins in stabilised index-2
// (GGL) form with two multipliers per held component, spin drives with one.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/io/case_spec.h"
#include "lib/sparse/csc_pattern.h"
#include "models/contact/bore.h"
#include "models/loads/load.h"
#include "models/loads/material_point.h"
#include "models/shot/assembler.h"
#include "models/shot/part_mesh.h"
#include "models/shot/shot_mesh.h"
#include "models/shot/shot_model_builder.h"

namespace shotdyn {

class ShotModel final : public DaeSystem {
 public:
  /// The model of contents built and checked by BuildShotModel.
  explicit ShotModel(ShotModelContents contents);
  /// Builds the model from a validated case: ShotModel(BuildShotModel(spec, extra_loads)).
  /// `extra_loads` are added to those the case describes (user-defined loads built in C++).
  explicit ShotModel(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads = {});
  ~ShotModel() override;
  ShotModel(const ShotModel&) = delete;
  ShotModel& operator=(const ShotModel&) = delete;

  // DaeSystem.
  [[nodiscard]] int Size() const override { return assembler_.Size(); }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return kinds_; }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return assembler_.Pattern(); }
  void InitialState(double t0, std::span<double> y0, std::span<double> yp0) const override;
  [[nodiscard]] std::string ComponentName(int i) const override;
  bool RateDiagonal(std::span<double> d) const override;

  // The model as built.
  /// The mesh the model is built on (parts, node numbering, node and point resolution).
  [[nodiscard]] const ShotMesh& Mesh() const { return mesh_; }
  /// The contributions in summation order (nodes, elements, pins, drives, loads).
  [[nodiscard]] const Assembler& GetAssembler() const { return assembler_; }
  [[nodiscard]] const std::vector<PartMesh>& Parts() const { return mesh_.Parts(); }
  [[nodiscard]] int NodeCount() const { return mesh_.NodeCount(); }
  /// Global node index of node `node` of part `part`.
  [[nodiscard]] int GlobalNode(int part, int node) const { return mesh_.GlobalNode(part, node); }
  [[nodiscard]] const MeshNode& Node(int global_node) const { return mesh_.Node(global_node); }
  [[nodiscard]] int PartOfNode(int global_node) const { return mesh_.PartOfNode(global_node); }
  /// "part.node[i]" of a global node, for messages and output columns.
  [[nodiscard]] std::string NodeLabel(int global_node) const { return mesh_.NodeLabel(global_node); }
  /// Resolves a case-file node reference (throws std::invalid_argument if it does not resolve).
  [[nodiscard]] int ResolveNode(const NodeRef& ref) const { return mesh_.ResolveNode(ref); }
  /// Global node whose spin angle turns the spin axes S (paper eq. 11).
  [[nodiscard]] int SpinReferenceNode() const { return spin_reference_node_; }
  [[nodiscard]] int MultiplierCount() const { return Size() - kNodeStateSize * mesh_.StateNodeCount(); }
  /// The barrel's mesh, or null; its node i is global node BarrelFirstNode() + i.
  [[nodiscard]] const PartMesh* Barrel() const { return mesh_.Barrel(); }
  [[nodiscard]] int BarrelFirstNode() const { return mesh_.BarrelFirstNode(); }
  [[nodiscard]] double TotalMass_kg() const { return mesh_.TotalMass_kg(); }
  /// Prescribed spin rate of drive `i` at time t [rad/s].
  [[nodiscard]] double DriveRate(size_t i, double t) const;

  /// Index of the part named `name` ("" = the first part); throws std::invalid_argument.
  [[nodiscard]] int PartIndex(const std::string& name) const { return mesh_.PartIndex(name); }
  using Attachment = ShotMesh::Attachment;
  /// ShotMesh::Attach.
  [[nodiscard]] Attachment Attach(const std::string& part, double station_m, double y_L = 0.0, double z_L = 0.0) const {
    return mesh_.Attach(part, station_m, y_L, z_L);
  }
  /// ShotMesh::PointAt.
  [[nodiscard]] MaterialPoint PointAt(const std::string& part, double station_m, double y_L = 0.0, double z_L = 0.0) const {
    return mesh_.PointAt(part, station_m, y_L, z_L);
  }
  /// A node at rest in its reference (stress-free) place.
  [[nodiscard]] NodeKinematics<double> ReferenceKinematics(int global_node) const { return mesh_.ReferenceKinematics(global_node); }
  /// True when the whole shot is one fused rigid body.
  [[nodiscard]] bool FusedRigid() const { return mesh_.FusedRigid(); }
  /// The bore, or null when the case has none.
  [[nodiscard]] const std::shared_ptr<const Bore>& GetBore() const { return mesh_.GetBore(); }
  /// The y, z translation that centres the seated bands (clearance ≤ 0) in the bore on
  /// average at t0 (bands on a [barrel]: in its drooped bore; zero without such bands);
  /// applied to the initial state when
  /// initial.seated is set.
  [[nodiscard]] Vec3<double> SeatingShift(double t0) const;
  /// Sum of the nodes' polar moments of inertia [kg m²].
  [[nodiscard]] double PolarInertia_kg_m2() const { return mesh_.PolarInertia_kg_m2(); }

  /// The loads acting on the shot (bands, pressure, gravity, interfaces, nodal forces…).
  [[nodiscard]] size_t LoadCount() const { return views_.loads.size(); }
  [[nodiscard]] const Load& LoadAt(size_t i) const { return *views_.loads[i]; }
  /// The bands among the loads (models/contact/band_contact.h), in case order.
  [[nodiscard]] std::span<const BandContact* const> Bands() const { return views_.bands; }
  /// The sabot–penetrator interface links among the loads (models/loads/part_interface.h),
  /// interface by interface, inner node by inner node.
  [[nodiscard]] std::span<const PartInterfaceLink* const> InterfaceLinks() const { return views_.interface_links; }
  /// With a [barrel]: the bands bearing on it (instead of Bands()), every load on it (weight,
  /// recoil system, breech pressure; the recoil system is among the loads above too), its
  /// cradle bearings, and the breech-pressure load (null without one).
  [[nodiscard]] std::span<const BandBarrelContact* const> BarrelBands() const { return views_.barrel_bands; }
  [[nodiscard]] std::span<const Load* const> BarrelLoads() const { return views_.barrel_loads; }
  [[nodiscard]] std::span<const SlidingBearing* const> Bearings() const { return views_.bearings; }
  [[nodiscard]] const Load* BreechPressureLoad() const { return views_.breech_pressure; }
  /// With a [barrel] and engraved rifling: the grooves' coupling, on the shot and the barrel.
  [[nodiscard]] std::span<const RiflingBarrelCoupling* const> BarrelRifling() const { return views_.barrel_rifling; }
  /// Gathers the states of a load's nodes from y (into x, one per load node).
  void GatherLoadState(const Load& load, std::span<const double> y, std::span<NodeKinematics<double>> x) const;

  /// Strain energy of all elements plus penalty springs [J] (for diagnostics).
  [[nodiscard]] double PotentialEnergy(std::span<const double> y) const;
  /// A support's force on the state, as the energy audit (models/energy) needs it: a
  /// constraint multiplier that is a force on one velocity component of a pinned node
  /// (power λ v_k) or a drive's torque λ about x_G (power λ x_Gᵀ ω), or a penalty pin's
  /// damper (power −c v_k²; its spring is in PotentialEnergy).
  struct SupportForce {
    enum class Kind { kPinMultiplier, kDriveMultiplier, kPinDamper };
    Kind kind = Kind::kPinMultiplier;
    int node = 0;
    int component = 0;      ///< 0 = x, 1 = y, 2 = z (pins)
    int multiplier = -1;    ///< state index of λ (multipliers)
    double damping_n_s_m = 0.0;  ///< (dampers)
  };
  [[nodiscard]] std::vector<SupportForce> SupportForces() const;
  /// Work potential of the case's constant nodal forces (gravity, [[nodal_force]]), −Σ F·p [J].
  [[nodiscard]] double LoadPotential(std::span<const double> y) const;

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override;
  EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values) const override;

 private:
  ShotMesh mesh_;
  Assembler assembler_;
  std::vector<ComponentKind> kinds_;
  ContributionViews views_;
  int spin_reference_node_ = 0;
  InitialSpec initial_;
  std::vector<double> barrel_y0_;
};

}  // namespace shotdyn
