#include "solvers/ida/held_jacobian_turn.h"

#include <algorithm>
#include <cmath>

namespace shotdyn {

HeldJacobianTurn::HeldJacobianTurn(const DaeSystem& system) {
  for (size_t i = 0; i < system.Kinds().size(); ++i)
    if (system.Kinds()[i] == ComponentKind::kAngularVelocity) angular_velocity_.push_back(i);
}

void HeldJacobianTurn::Hold(double t, std::span<const double> y) {
  held_t_ = t;
  held_rate_rad_s_ = LargestRate(y);
}

double HeldJacobianTurn::TurnAtRateOf(double t, std::span<const double> y) const {
  return LargestRate(y) * std::abs(t - held_t_);
}

double HeldJacobianTurn::TurnAtHeldRate(double t) const { return held_rate_rad_s_ * std::abs(t - held_t_); }

double HeldJacobianTurn::LargestRate(std::span<const double> y) const {
  double rate_rad_s = 0.0;
  for (const size_t i : angular_velocity_) rate_rad_s = std::max(rate_rad_s, std::abs(y[i]));
  return rate_rad_s;
}

}  // namespace shotdyn
