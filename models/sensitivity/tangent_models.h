#pragma once
// Case keys the residual is not affine in, but that enter it only through internal
// quantities θ(p) it is affine in, with θ(p) known in closed form:
//
//   F(p) = F(θ(p)),  F affine in θ   ⇒   ∂F/∂p = Σ_k ∂F/∂θ_k θ'_k(p)
//                                           = (F(θ + Δ θ') − F(θ)) / Δ   (exactly),
//
// so a copy of the model with θ moved along its exact tangent, θ + Δ θ'(p), is a "shifted
// system" for AffineSensitivity (lib/dae/affine_sensitivity.h), whose secant and affinity
// check then hold as for the affine keys. The keys:
//
// - a part's Poisson ratio ν (`part.NAME.material.nu`): it enters only the elements' local
//   stiffness k_local (GJ/l through G = E/(2(1+ν)), the bending entries through
//   Φ = 12EI/(κGAl²), κ Cowper's), and the residual is linear in k_local (internal force
//   Bᵀ k_local d, damping β k_local ḋ);
// - a band's tilt angle (`band.NAME.tilt[0|1]`, about y_L and z_L): it enters only the band
//   axis a_L = R_z(θ_z) R_y(θ_y) e_x, which appears only in the tilt moment
//   k_θ (R_GL a_L) × t, linear in a_L;
// - a band's clearance (`band.NAME.clearance`): the law is not affine in it (the smoothed
//   ramps, the band radius r_bore − c), so the copy is the base model plus a load whose
//   wrench is Δ ∂W/∂c of that band, by forward-mode AD through the same law
//   (models/sensitivity/band_clearance_derivative.h); F is linear in an added load. The
//   side of an interference fit (the sign of c) and the seating it decides stay the base's;
// - a band's offset off the axis (`band.NAME.offset[0|1]`, along y_L and z_L): the law, the
//   friction lever and the point's share between the nodes follow the band centre, and so
//   does the engraved rifling at that band: the copy is the base plus a load whose wrench
//   is Δ ∂W/∂o by forward-mode AD (models/sensitivity/band_offset_derivative.h). A seated
//   band's offset also moves the initial state (the seating shift centres the seated bands),
//   so that copy starts at y0 + Δ s0, y'0 + Δ s'0 (models/sensitivity/started_tangent_system.h).
//
// Nothing else (mesh, other loads; the initial state, except through the seating) depends on
// these keys, which the affinity check of the initial state and of the residual (at 2Δ along
// the tangent) confirms.

#include <memory>
#include <string>

#include "lib/dae/dae_system.h"
#include "lib/io/case_spec.h"
#include "models/beam/beam_element.h"
#include "models/beam/section.h"
#include "lib/math/rotation.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

struct TangentTarget {
  enum class Kind { kNone, kPoissonRatio, kBandTilt, kBandClearance, kBandOffset };
  Kind kind = Kind::kNone;
  std::string name;   ///< the part's or band's name
  int component = 0;  ///< tilt: 0 about y_L, 1 about z_L; offset: 0 along y_L, 1 along z_L
};

/// Which tangent key `key` is, from the case at the key's base value (`base`) and at another
/// value (`moved`): kNone for any other key (the affine path).
[[nodiscard]] TangentTarget FindTangentTarget(const std::string& key, const CaseSpec& base, const CaseSpec& moved);

/// The model of `spec` with the target's θ moved by `step` θ'(p), or with `step` ∂W/∂c or
/// ∂W/∂o added (see above); an offset's copy starts at `base`'s initial state at t0 moved
/// along its sensitivity (`base` must outlive it). Throws std::invalid_argument when the
/// target is not in the model (a rigid part has no elements; a band on a flexible barrel is
/// not a BandContact).
[[nodiscard]] std::unique_ptr<const DaeSystem> TangentModel(const ShotModel& base, const CaseSpec& spec,
                                                            const TangentTarget& target, double step, double t0);

/// dk_local/dν of an element of `section` with constants `stiffness` (E and G = E/(2(1+ν)))
/// at ν: torsion −GJ/(l(1+ν)); bending entries c(4+Φ), c(2−Φ) with c = EI/(l(1+Φ)) both
/// −3EI/(l(1+Φ)²) dΦ/dν, dΦ/dν = Φ (6a + 12m²) / ((7+6ν)a + (20+12ν)m²), a = (1+m²)²,
/// m = d_i/d_o (Φ ∝ 1/(κG), affine in ν); axial 0.
[[nodiscard]] LocalStiffness LocalStiffnessPoissonDerivative(const ElementStiffness& stiffness,
                                                             const TubeSection& section, double nu);

/// The band axis a_L(θ_y, θ_z) = R_z(θ_z) R_y(θ_y) e_x = (cos θ_y cos θ_z, cos θ_y sin θ_z, −sin θ_y)
/// and its derivative in angle `component` (0: θ_y, 1: θ_z).
[[nodiscard]] Vec3<double> BandAxis(double tilt_y_rad, double tilt_z_rad);
[[nodiscard]] Vec3<double> BandAxisDerivative(double tilt_y_rad, double tilt_z_rad, int component);

}  // namespace shotdyn
