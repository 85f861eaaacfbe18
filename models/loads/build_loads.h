#pragma once
// Builds the loads a case describes (nodal forces, gravity, base pressure, distributed
// axial force, bands against the bore, rifling, sabot–penetrator interfaces, user loads) on
// a complete mesh (models/shot/shot_mesh.h); called by BuildShotModel.

#include <memory>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/contact/band_force_law.h"
#include "models/loads/load.h"

namespace shotdyn {

class BandContact;
class ConstantNodalForce;
class PartInterfaceLink;
class RiflingCoupling;
class ShotMesh;

/// The loads in build order, and typed views of the kinds the model queries (the seating
/// shift reads the bands, the load potential the constant forces, the validations and tests
/// the interface links), so nothing casts.
struct CaseLoads {
  std::vector<std::unique_ptr<Load>> loads;
  std::vector<const BandContact*> bands;
  std::vector<const ConstantNodalForce*> constant_forces;
  std::vector<const PartInterfaceLink*> interface_links;
  const RiflingCoupling* rifling = nullptr;  ///< engraved rifling against the rigid bore, else null
};

/// With a [barrel] the bands are left out (BuildShotModel puts them on the barrel).
[[nodiscard]] CaseLoads BuildLoads(const CaseSpec& spec, const ShotMesh& mesh);

/// A band's contact parameters on the mesh (its material point, axis, law, twist).
[[nodiscard]] BandContactParams MakeBandParams(const CaseSpec& spec, const ShotMesh& mesh, const BandSpec& band,
                                               const TwistLaw& twist);

}  // namespace shotdyn
