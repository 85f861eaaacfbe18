#pragma once
// The barrel's contributions to a residual DAE, on nodes first_node .. first_node + N of the
// state (13 values each, the shot's node layout): every node's inertia, the beam elements,
// then the loads on the barrel alone (its weight, the cradle bearings it slides through (models/barrel/sliding_bearing.h), the recoil system
// with its roll key). The same list serves the coupled shot-and-barrel model
// (models/shot/shot_model_builder.cpp, after the shot's) and the barrel alone
// (BarrelModel: the static droop, the validations). The breech pressure, which reads the
// shot's base, is added by the shot model's builder.

#include <memory>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/coupling/beam_path.h"
#include "models/shot/contribution.h"
#include "models/shot/part_mesh.h"

namespace shotdyn {

class Load;
class SlidingBearing;

struct BarrelContributionOptions {
  int first_node = 0;
  /// An axial spring holding the breech at its reference x [N/m] (the static solve's battery
  /// latch, so that free recoil still has one static equilibrium); 0 in a firing.
  double latch_stiffness_n_m = 0.0;
  double gyro_factor = 1.0;  ///< RunSpec::test_only_gyroscopic_factor
};

/// The barrel's elements along x (global nodes from first_node), for loads at moving stations.
[[nodiscard]] BeamPath BarrelPath(const PartMesh& mesh, int first_node);

/// Roll stiffness of the cradle key: recoil.roll_stiffness, or 100 × GJ/L of the barrel's
/// rear element over its length (a key far stiffer than the barrel in torsion).
[[nodiscard]] double BarrelRollStiffness(const BarrelSpec& spec, const PartMesh& mesh);

/// Typed views of what AddBarrelContributions made, for the model's queries (outputs, the
/// energy audit), taken as each is created so nobody has to ask a contribution its kind.
struct BarrelContributionViews {
  std::vector<const Load*> loads;               ///< the weight of every node, then the recoil system
  std::vector<const SlidingBearing*> bearings;  ///< in case order
};

/// Appends the contributions (above) in summation order; `gravity` weighs every node. When
/// `views` is given, the loads and bearings appended are also listed there.
void AddBarrelContributions(const BarrelSpec& spec, const PartMesh& mesh, const GravitySpec& gravity,
                            const BarrelContributionOptions& options, std::vector<std::unique_ptr<Contribution>>& out,
                            BarrelContributionViews* views = nullptr);

}  // namespace shotdyn
