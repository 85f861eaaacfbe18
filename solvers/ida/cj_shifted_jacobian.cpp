#include "solvers/ida/cj_shifted_jacobian.h"

#include <algorithm>

namespace shotdyn {

CjShiftedJacobian::CjShiftedJacobian(const DaeSystem& system, const CscPattern& pattern, int max_shifts) {
  if (max_shifts <= 0) return;
  std::vector<double> d(static_cast<size_t>(system.Size()));
  if (!system.RateDiagonal(d)) return;
  for (size_t i = 0; i < d.size(); ++i) {
    if (d[i] == 0.0) continue;
    const auto k = pattern.Find(static_cast<CscPattern::Index>(i), static_cast<CscPattern::Index>(i));
    if (k < 0) return;  // a rate term off the pattern: cannot shift, stay disabled
    diagonal_entry_.push_back(k);
    diagonal_.push_back(d[i]);
  }
  held_.resize(static_cast<size_t>(pattern.NonZeros()));
  max_shifts_ = max_shifts;
}

bool CjShiftedJacobian::TryShift(long steps, double turn_rad, double cj, std::span<double> values) {
  const bool same_step = steps == steps_at_last_request_;
  steps_at_last_request_ = steps;
  if (!Enabled() || !holding_ || same_step || shifts_in_a_row_ >= max_shifts_ || turn_rad > kMaxTurn_rad)
    return false;
  std::copy(held_.begin(), held_.end(), values.begin());
  const double delta_cj = cj - held_cj_;
  for (size_t j = 0; j < diagonal_entry_.size(); ++j)
    values[static_cast<size_t>(diagonal_entry_[j])] += delta_cj * diagonal_[j];
  ++shifts_in_a_row_;
  ++shifts_total_;
  return true;
}

void CjShiftedJacobian::Hold(long steps, double cj, std::span<const double> values) {
  steps_at_last_request_ = steps;
  if (!Enabled()) return;
  std::copy(values.begin(), values.end(), held_.begin());
  held_cj_ = cj;
  holding_ = true;
  shifts_in_a_row_ = 0;
}

}  // namespace shotdyn
