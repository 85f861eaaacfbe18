#include "lib/dae/dae_system.h"

#include <algorithm>
#include <cassert>

namespace shotdyn {

bool DaeSystem::HasAlgebraic() const {
  const auto& k = Kinds();
  return std::any_of(k.begin(), k.end(), [](ComponentKind c) { return c == ComponentKind::kMultiplier; });
}

EvalStatus DaeSystem::Residual(double t, std::span<const double> y, std::span<const double> yp,
                               std::span<double> r) const {
  assert(static_cast<int>(y.size()) == Size() && static_cast<int>(yp.size()) == Size() &&
         static_cast<int>(r.size()) == Size());
  return DoResidual(t, y, yp, r);
}

EvalStatus DaeSystem::Jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                               std::span<double> values) const {
  assert(static_cast<int>(y.size()) == Size() && static_cast<int>(yp.size()) == Size());
  assert(static_cast<CscPattern::Index>(values.size()) == JacobianPattern().NonZeros());
  return DoJacobian(t, y, yp, cj, values);
}

bool DaeSystem::RateDiagonal(std::span<double> /*d*/) const { return false; }

std::string DaeSystem::ComponentName(int i) const { return "y[" + std::to_string(i) + "]"; }

}  // namespace shotdyn
