#pragma once
// A part's bow as a sensitivity key (`part.NAME.bow.amplitude_y`, `amplitude_z`; a table's
// `y[k]`, `z[k]` take the same path, untested). The bow is the stress-free reference
// geometry. It sets each node's reference place p0 (linear in the key: BowOffset is), its
// reference axes q0 (x_L on the normalised chord of its neighbours: not linear) and each
// element's reference length l0,
// stiffness K_l(l0) (EA/l0, GJ/l0, Φ ∝ 1/l0²) and c_a, c_b: through them the residual, which
// is not affine in the key, and the initial state (the nodes start on the bowed line, each
// moving at spin × offset, their axes on the bowed tangent).
//
// Exactly, with p the key:
//   δp0_n = (p0_n(p + Δ) − p0_n(p)) / Δ     (the secant of an affine map, checked at 2Δ);
//   δq0_n, δl0, δc_a, δc_b: forward-mode AD in p of the formulas of BuildPartMesh and
//     MakeBeamElement (their values are checked against the mesh's), δK_l = ∂K_l/∂l0 δl0;
//   ∂F/∂p = −Σ_e ∂(loads_e)/∂p (ElementLoadsReferenceDerivative, models/beam/beam_element.h)
//     + the pins' terms (their residual is affine in the target, a node's p0)
//     − Σ_links ∂(loads)/∂(d0_L, c_i) (δd0_L, δc_i) of the part interfaces' links that touch
//     the part: δd0_L, δc_i by forward AD through BuildPartInterface's formulas (d0_L =
//     R(q0_O)ᵀ (p0_i − p0_a − r0_O), c_i = q0_i* ⊗ q0_O of the bowed p0, q0), the loads' by
//     forward AD through the link's Compute in its reference data
//     (PartInterfaceLink::ReferenceDerivative);
//   s(0) = ∂y0/∂p: positions δp0 + δs, velocities Ω e_x × (0, (δp0 + δs)_y, (δp0 + δs)_z)
//     + ω0 × (δp0 + δs − δcg), orientations δq0, body rates δ(R(q0))ᵀ (Ω e_x + ω0), with δs
//     the seating shift's derivative at a seated start (ShotModel::SeatingShift: minus the
//     mean of the seated bands' reference centres' offsets from the bore centreline; the
//     centres by forward AD through their material points, the centreline's by its slope at
//     t0, one-sided at a profile's row); and from D y'0 = −F(t0, y0, 0)
//     (ShotModel::InitialState), D s'(0) = −(∂F/∂y s(0) + ∂F/∂p) on the differential rows.
// The "shifted system" AffineSensitivity takes (lib/dae/affine_sensitivity.h) is then
// BowTangentSystem: F + Δ ∂F/∂p, started at (y0 + Δ s0, y'0 + Δ s'0). It is affine in Δ by
// construction, so its secant is ∂F/∂p and s(0) exactly.
//
// Refused (std::invalid_argument; the caller names the key): a rigid part or a fused rigid
// shot (the body's CG and inertias move with the bow, nonlinearly), a [barrel], a penalty
// pin whose default stiffness follows the bowed elements' length. Every other load is
// placed by station and local offset (ShotMesh::Attach, PointAt), which the bow does not
// move.

#include <memory>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/io/case_spec.h"
#include "models/beam/beam_element.h"
#include "models/loads/part_interface.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

/// The part whose bow differs between `base` and `moved` (the case read with the key
/// moved), or "" when no bow moved.
[[nodiscard]] std::string BowPartMoved(const CaseSpec& base, const CaseSpec& moved);

/// ∂K_l/∂l0 of an element with constants `stiffness` (Φ = Φ(l0) ∝ 1/l0²): axial −EA/l0²,
/// torsion −GJ/l0², bending (EI/l0²) (6Φ/(1+Φ)² − (4+Φ)/(1+Φ)) on the diagonal pairs and
/// (EI/l0²) (6Φ/(1+Φ)² − (2−Φ)/(1+Φ)) on the coupling pairs.
[[nodiscard]] LocalStiffness LocalStiffnessLengthDerivative(const ElementStiffness& stiffness);

/// ∂F/∂p and ∂y0/∂p of the bow of one part (see above).
class BowDerivative {
 public:
  /// `at_step`, `at_twice`: the case with the key at p + Δ and p + 2Δ. Throws
  /// std::invalid_argument for a refused model (above) or a bow that does not move the nodes
  /// affinely (a table's station `x[k]`).
  BowDerivative(const ShotModel& base, const CaseSpec& base_spec, const CaseSpec& at_step, const CaseSpec& at_twice,
                double step);

  /// r += scale ∂F/∂p at (y, y'). Does not allocate.
  void AddParameterDerivative(double scale, std::span<const double> y, std::span<double> r) const;
  /// s0 = ∂y0/∂p and s'0 (above) at the base's initial state.
  void InitialSensitivity(double t0, std::span<double> s0, std::span<double> sp0) const;
  [[nodiscard]] const ShotModel& Base() const { return base_; }

 private:
  struct Element {
    int a = 0, b = 0;
    BeamElementData data;
    BeamElementDataDerivative derivative;
  };
  struct ConstantRow {  // ∂F_row/∂p that does not depend on the state (a pin's target)
    size_t row = 0;
    double value = 0.0;
  };
  struct Link {  // an interface link on the part and the derivative of its reference data
    const PartInterfaceLink* link = nullptr;
    Vec3<double> dd0_L = Vec3<double>::Zero();
    Quat<double> dc_i = Quat<double>::Zero();
  };
  struct SeatedBand {  // a seated band's reference centre: its x and derivative
    double x_m = 0.0;
    Vec3<double> dc_G = Vec3<double>::Zero();
  };
  /// ∂(seating shift)/∂p at t0 (zero without a seated start).
  [[nodiscard]] Vec3<double> SeatingShiftDerivative(double t0) const;
  /// s0 += the seating shift's part: every node's position and its spin × offset, ω0 × offset velocity.
  void AddSeatingShift(double t0, std::span<double> s0) const;

  const ShotModel& base_;
  std::vector<Element> elements_;
  std::vector<ConstantRow> pin_rows_;
  std::vector<Link> links_;
  std::vector<SeatedBand> seated_;  // every seated band at a seated start (off the part: dc = 0)
  Vec3<double> spin_ = Vec3<double>::Zero(), w0_ = Vec3<double>::Zero();
  std::vector<double> s0_;  // without the seating shift's part (it needs t0)
};

/// F + step ∂F/∂p, started at the base's initial state at t0 plus step (s0, s'0): the
/// shifted system of AffineSensitivity for a bow (a StartedTangentSystem,
/// models/sensitivity/started_tangent_system.h).
[[nodiscard]] std::unique_ptr<const DaeSystem> BowTangentSystem(std::shared_ptr<const BowDerivative> derivative,
                                                                double step, double t0);

}  // namespace shotdyn
