#pragma once
// BuildShotModel: everything a ShotModel is made of, resolved and cross-checked before the
// model exists, so the model is immutable and valid by construction (docs/architecture.md).
//   1. the mesh (ShotMesh: parts, required stations, node numbering, the bore);
//   2. the contributions, in the order their terms are summed into each residual entry:
//      every node's inertia, the beam elements (parts in case order), the pins, the spin
//      drives, then the loads (the case's, BuildLoads, then `extra_loads`), each load through
//      the LoadContribution adapter (a constant force without a moment, such as a node's
//      weight, through ConstantForceContribution: LoadAsContribution);
//   2b. with a [barrel], its nodes' inertia, elements, weight, bearings and recoil system
//      (models/barrel/barrel_contributions.h) right after the shot's elements, and the
//      breech pressure after the loads; its nodes follow the shot's in the state;
//   3. the state layout: 13 values per node (shot, then barrel), then the pins' multipliers (λ then μ per pin)
//      and one per drive; and the spin reference node.
// The checks the reader cannot do are here: an axis pin's node on the axis, a drive's rate
// at t = 0 against the initial spin, bands that need a bore, a load's nodes.

#include <memory>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/loads/load.h"
#include "models/shot/contribution.h"
#include "models/shot/shot_mesh.h"

namespace shotdyn {

class BandContact;
class BeamContribution;
class BandBarrelContact;
class ConstantNodalForce;
class PartInterfaceLink;
class Pin;
class RiflingBarrelCoupling;
class RiflingCoupling;
class SlidingBearing;
class SpinDrive;

/// Typed views into the contributions, for the model's queries (loads by index, the bands'
/// seating shift, the constant forces' potential, the drives' rates, the supports' forces
/// for the energy audit, the interface links' channels).
struct ContributionViews {
  std::vector<const Load*> loads;
  std::vector<const BandContact*> bands;
  /// Parallel to `bands`: the contribution that carries each, and the shot's beam elements (not
  /// the barrel's), so that a tangent model (models/sensitivity/tangent_models.h) can swap one
  /// out by identity without asking any contribution its kind.
  std::vector<const Contribution*> band_contributions;
  std::vector<const BeamContribution*> beams;
  std::vector<const ConstantNodalForce*> constant_forces;
  std::vector<const PartInterfaceLink*> interface_links;
  std::vector<const SpinDrive*> drives;
  std::vector<const Pin*> pins;
  std::vector<const BandBarrelContact*> barrel_bands;  ///< with a [barrel]: the bands on it
  /// With a [barrel]: every load on it (its weight, the recoil system, the breech pressure),
  /// whether or not it is among `loads` (those with output channels are), and its bearings.
  std::vector<const Load*> barrel_loads;
  std::vector<const SlidingBearing*> bearings;         ///< with a [barrel]: its cradle bearings, in case order
  const Load* breech_pressure = nullptr;               ///< with a [barrel] and breech pressure (not among `loads`)
  /// Engraved rifling against the rigid bore (among `loads`), else null.
  const RiflingCoupling* rifling = nullptr;
  /// With a [barrel] and engraved rifling: the rifling against the barrel.
  std::vector<const RiflingBarrelCoupling*> barrel_rifling;
};

struct ShotModelContents {
  explicit ShotModelContents(ShotMesh m) : mesh(std::move(m)) {}
  ShotMesh mesh;
  int size = 0;  ///< unknowns: kNodeStateSize per node, then the multipliers
  /// In summation order (above); the model's Assembler owns them.
  std::vector<std::unique_ptr<Contribution>> contributions;
  ContributionViews views;
  int spin_reference_node = 0;
  InitialSpec initial;
  /// The barrel's initial state (13 per barrel node): its static droop, or its reference
  /// place at rest; empty without a barrel.
  std::vector<double> barrel_y0;
};

/// Builds the contents of the model of a validated case; `extra_loads` (user loads built in
/// C++) come after the case's. Throws std::invalid_argument for a reference that does not
/// resolve or a failed cross-check, naming the case key.
[[nodiscard]] ShotModelContents BuildShotModel(const CaseSpec& spec, std::vector<std::unique_ptr<Load>> extra_loads = {});

}  // namespace shotdyn
