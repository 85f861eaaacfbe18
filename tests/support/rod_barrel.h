#pragma once
// Test tool: a short rod shot inside a free rod "barrel", for the model tests of the couplings
// between the shot and the barrel (band contact, rifling) in a whole run.

#include <array>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/coupling/beam_path.h"
#include "models/shot/shot_model_builder.h"
#include "support/case_builders.h"

namespace shotdyn::testing {

/// Part "shot" (4 elements, 0.2 m, ⌀ 0.02, its base at x = 0.1 m) and part "barrel" (10
/// elements of 0.1 m, ⌀ 0.08), both free steel rods; the shot pushed at its rear node by
/// (fx, fy) [N]; run to 4 ms.
inline CaseSpec ShotInRodBarrel(double fx_n, double fy_n = 0.0) {
  CaseSpec spec = RodCase(4, 0.2, 0.02);
  spec.parts[0].name = "shot";
  spec.parts[0].base_x_m = 0.1;
  PartSpec barrel = RodCase(10, 1.0, 0.08).parts[0];
  barrel.name = "barrel";
  spec.parts.push_back(barrel);
  spec.run.t_end_s = 4e-3;
  NodalForceSpec push;
  push.at.part = "shot";
  push.at.node = 0;
  push.fx_n = fx_n;
  push.fy_n = fy_n;
  spec.forces.push_back(push);
  return spec;
}

/// The barrel's 10 elements (part 1 of ShotInRodBarrel) as a coupling's path, each with its
/// nodes' reference x.
inline BeamPath RodBarrelPath(const ShotModelContents& c) {
  std::vector<std::array<int, 2>> elements;
  std::vector<std::array<double, 2>> ref;
  for (int e = 0; e < 10; ++e) {
    const int a = c.mesh.GlobalNode(1, e);
    elements.push_back({a, a + 1});
    ref.push_back({c.mesh.Node(a).p0_GN_G(0), c.mesh.Node(a + 1).p0_GN_G(0)});
  }
  return BeamPath(elements, ref);
}

}  // namespace shotdyn::testing
