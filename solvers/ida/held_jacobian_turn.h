#pragma once
// How far the state has turned since IDA's held Newton matrix was evaluated (issue 17).
// Private to solvers/ida.
//
// The matrix is assembled in gun axes, so a node spinning at ω turns its blocks by about
// ω (t − t_J) against the current state, t_J the time of the matrix's model evaluation. The
// turn is estimated as |ω|max |t − t_J|, |ω|max the largest |angular-velocity component| of a
// state. Two bounds read it, from the one record of t_J kept here:
// - CjShiftedJacobian refuses to shift a matrix turned by more than its kMaxTurn_rad, at the
//   rate of the state the Jacobian is asked for (TurnAtRateOf);
// - IDA's Newton rebuilds a matrix turned by more than SolverOptions::jacobian_max_turn_rad
//   (refreshing_newton.h), at the rate held at t_J (TurnAtHeldRate): its test runs before the
//   step's iteration, with no state of that step to hand.
// The two rates differ as the state's rates move between t_J and t, and each bound keeps the
// rate it was measured with. The shift bound does fire on the default round: without it, or
// at the held rate, the run keeps its 5838 steps and 7 Jacobians but its history differs from
// t = 5.28 ms on (launch rates by ≈ 5e-7 relative, bounce velocity z by 5e-6).

#include <span>
#include <vector>

#include "lib/dae/dae_system.h"

namespace shotdyn {

class HeldJacobianTurn {
 public:
  /// Watches the components of `system` of kind kAngularVelocity.
  explicit HeldJacobianTurn(const DaeSystem& system);

  /// Records a model evaluation of the Newton matrix at time `t` and state `y`.
  void Hold(double t, std::span<const double> y);
  /// The turn by time `t` since the recorded evaluation at the rate of `y` [rad]:
  /// LargestRate(y) |t − t_J| (t_J = 0 while none is recorded).
  [[nodiscard]] double TurnAtRateOf(double t, std::span<const double> y) const;
  /// The same at the rate recorded with the evaluation [rad]; 0 while none is recorded.
  [[nodiscard]] double TurnAtHeldRate(double t) const;
  /// |ω|max of `y`: its largest |angular-velocity component| [rad/s]; 0 if it has none.
  [[nodiscard]] double LargestRate(std::span<const double> y) const;

 private:
  std::vector<size_t> angular_velocity_;  // components of kind kAngularVelocity
  double held_t_ = 0.0;                   // t_J
  double held_rate_rad_s_ = 0.0;          // |ω|max at t_J; 0 while nothing is held
};

}  // namespace shotdyn
