#pragma once
// IDA's Newton matrix J = ∂F/∂y + cj ∂F/∂y' kept across a change of cj (issue 17).
// Private to solvers/ida.
//
// IDA 6.4 asks for a new Jacobian whenever cj = α/h has moved by more than
// IDASetDeltaCjLSetup (25 %) since the last one, i.e. at most step-size changes, even when
// the held matrix still converges Newton in one iteration. On the fired round that was
// about 23 evaluations of ≈ 170 residuals each, a quarter of the run. Where ∂F/∂y' is a
// constant diagonal D (DaeSystem::RateDiagonal: the shot's diag(1, m, 1, I)), the matrix
// for the new cj is the held one shifted on its diagonal, J(cj) = J(cj₀) + (cj − cj₀) D:
// exact in cj, and as stale in the state as IDA's own held matrix between set-ups.
// The model is evaluated afresh when there is nothing held, when IDA asks again with no
// step accepted since its last request (a Newton failure or a rejected step at this step:
// the held matrix may be what failed), after `max_shifts` shifts in a row, or once the
// state has turned by more than kMaxTurn_rad since the held evaluation (the matrix is
// assembled in gun axes; the caller measures the turn with HeldJacobianTurn).

#include <span>
#include <vector>

#include "lib/dae/dae_system.h"

namespace shotdyn {

class CjShiftedJacobian {
 public:
  /// Disabled (every request evaluates the model) unless `system` has a constant rate
  /// diagonal whose non-zeros all lie on `pattern`'s diagonal, or if `max_shifts` is 0.
  CjShiftedJacobian(const DaeSystem& system, const CscPattern& pattern, int max_shifts);

  /// Largest turn of the state since the held evaluation that a shift may bridge [rad].
  /// Measured (docs/solvers.md): on the spinning whirl rod (127 rad/s, steps ≈ 80 µs) shifts
  /// without this bound cost 25 % more Newton iterations; 0.01 rad is about one of its steps,
  /// while the fired round (|ω| ≲ 1 rad/s) is not limited by it.
  static constexpr double kMaxTurn_rad = 0.01;

  /// The Newton matrix for `cj` into `values` (pattern order) from the held one, if allowed
  /// now; `steps` is IDA's count of accepted steps, `turn_rad` the state's turn since the
  /// held evaluation (HeldJacobianTurn::TurnAtRateOf). False: evaluate the model, then Hold().
  bool TryShift(long steps, double turn_rad, double cj, std::span<double> values);
  /// Keeps a fresh evaluation at `cj` (pattern order) as the held matrix.
  void Hold(long steps, double cj, std::span<const double> values);

  [[nodiscard]] bool Enabled() const { return max_shifts_ > 0; }
  /// Requests answered by a shift (no model evaluation).
  [[nodiscard]] long Shifts() const { return shifts_total_; }

 private:
  int max_shifts_ = 0;
  std::vector<CscPattern::Index> diagonal_entry_;  // value position of (i, i) where D_ii ≠ 0
  std::vector<double> diagonal_;                   // that D_ii
  std::vector<double> held_;                       // J(cj₀), pattern order
  double held_cj_ = 0.0;
  bool holding_ = false;
  long steps_at_last_request_ = -1;
  int shifts_in_a_row_ = 0;
  long shifts_total_ = 0;
};

}  // namespace shotdyn
