#pragma once
// The scale against which a launch parameter's mesh or tolerance error is judged (the GCI of
// `shotdyn converge`, the convergence validation). A relative error against the parameter's
// own value is meaningless when that value is near zero on a given round (the yaw rate of a
// round that mostly pitches, the spin on a smooth bore, the axial acceleration once the base
// pressure has vented at exit), so each parameter is measured against the size of its kind
// of motion on the round:
//
//   pitch, yaw                       max(|pitch|, |yaw|)
//   pitch rate, yaw rate             max(|pitch rate|, |yaw rate|): the largest transverse rate
//   bounce y, z                      max(|bounce y|, |bounce z|)
//   bounce velocity y, z             max(|bounce velocity y|, |bounce velocity z|)
//   spin rate                        max(|spin rate|, |pitch rate|, |yaw rate|)
//   bends (at exit, by part, max)    the largest of them
//   axial acceleration               axial velocity / time at exit (the mean in-bore acceleration)
//   muzzle y, z (and their rates)    max(|muzzle y|, |muzzle z|), and so for the rates
//   muzzle pitch, yaw (and rates)    max(|muzzle pitch|, |muzzle yaw|), and so for the rates
//   time, travel, axial velocity     their own magnitude (never near zero)
//
// Names are those of summary.json's `launch.at_exit` (`t_s`, `pitch_rate_rad_s`, …,
// `bend_by_part_m.<part>`, the barrel's `barrel.muzzle_y_m`, …) and `max_bend_in_bore_m`.

#include <map>
#include <string>

namespace shotdyn {

/// A launch value whose mesh changes stay below this fraction of its scale is converged for
/// any use: 200× under the 2 % GCI target, where the exit-time interpolation, round-off and
/// the solver's error control, not the mesh, set the differences (e.g. the muzzle velocity's
/// 1e-6 relative changes), so an order read from them would be noise.
inline constexpr double kLaunchNoiseFraction = 1e-4;

struct LaunchScale {
  double value = 0.0;  ///< ≥ 0; 0 only when every quantity it is built from is 0
  std::string basis;   ///< what it is, for reports ("max(|pitch rate|, |yaw rate|)")
};

/// The scale of parameter `name` from `values` (every launch parameter by name, normally
/// at the finest mesh); a name not in `values` counts as 0.
[[nodiscard]] LaunchScale LaunchParameterScale(const std::string& name, const std::map<std::string, double>& values);

}  // namespace shotdyn
