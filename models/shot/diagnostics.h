#pragma once
// Quantities derived from a state of a ShotModel: energies, momenta, spin of
// the reference node, displacements in the spin axes, quaternion norm drift.

#include <span>

#include "lib/math/rotation.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

struct ShotInvariants {
  double kinetic_energy_j = 0.0;    ///< Σ ½ m v² + ½ ωᵀ I ω
  double potential_energy_j = 0.0;  ///< strain energy + penalty springs
  double load_potential_j = 0.0;    ///< −Σ F·p of the constant nodal forces
  [[nodiscard]] double TotalEnergy_j() const { return kinetic_energy_j + potential_energy_j + load_potential_j; }
  Vec3<double> linear_momentum_G = Vec3<double>::Zero();   ///< Σ m v [kg m/s]
  Vec3<double> angular_momentum_G = Vec3<double>::Zero();  ///< Σ p × m v + T_L I ω about the gun origin [kg m²/s]
  Vec3<double> cg_G = Vec3<double>::Zero();                ///< mass-weighted centre of gravity [m]
  double max_quaternion_drift = 0.0;                       ///< max over nodes of | |q| − 1 |
};

[[nodiscard]] ShotInvariants ComputeInvariants(const ShotModel& model, std::span<const double> y);

/// Angular velocity of a node about the bore axis x_G [rad/s].
[[nodiscard]] double NodeSpinRate(std::span<const double> y, int global_node);

/// Spin angle of a node about x_G relative to its reference orientation, in (−π, π] [rad]
/// (twist part of q_GL ⊗ conj(q0_GL)); callers unwrap it over time.
[[nodiscard]] double NodeSpinAngle(const ShotModel& model, std::span<const double> y, int global_node);

/// Paper eq. 11: T_S, the spin axes S in G, turned about x_G by the spin angle φ.
[[nodiscard]] Mat3<double> SpinAxes(double spin_angle_rad);

[[nodiscard]] Vec3<double> NodePosition(std::span<const double> y, int global_node);
[[nodiscard]] Vec3<double> NodeVelocity(std::span<const double> y, int global_node);
[[nodiscard]] Quat<double> NodeOrientation(std::span<const double> y, int global_node);

}  // namespace shotdyn
