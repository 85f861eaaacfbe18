#pragma once
// Smooth scalar functions used by contact and friction laws, written once for double
// and lifted to forward-mode AD by the chain rule (value and slope computed in double).
//
//   SmoothRamp(x, ε)  = ε ln(1 + e^{x/ε})      ≈ max(x, 0), C∞, error ≤ ε ln 2 at x = 0
//   SmoothStep(x, ε)  = 1 / (1 + e^{−x/ε})     ≈ H(x), the slope of SmoothRamp
//   SmoothSign(x, ε)  = tanh(x / ε)            ≈ sign(x), regularised Coulomb friction
//   SmoothNorm(v, η)  = sqrt(|v|² + η²)        ≈ |v|, differentiable at v = 0

#include <cmath>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace shotdyn {

/// Value f and slope df of a scalar function, applied to x of any scalar type.
inline double LiftScalar(double /*x*/, double f, double /*df*/) { return f; }
template <class D>
Eigen::AutoDiffScalar<D> LiftScalar(const Eigen::AutoDiffScalar<D>& x, double f, double df) {
  return Eigen::AutoDiffScalar<D>(f, x.derivatives() * df);
}
inline double ValueOf(double x) { return x; }
template <class D>
double ValueOf(const Eigen::AutoDiffScalar<D>& x) {
  return x.value();
}

inline void SmoothRampValue(double x, double eps, double& f, double& df) {
  const double u = x / eps;
  if (u > 0) {
    const double e = std::exp(-u);
    f = x + eps * std::log1p(e);
    df = 1.0 / (1.0 + e);
  } else {
    const double e = std::exp(u);
    f = eps * std::log1p(e);
    df = e / (1.0 + e);
  }
}

template <class S>
S SmoothRamp(const S& x, double eps) {
  double f = 0, df = 0;
  SmoothRampValue(ValueOf(x), eps, f, df);
  return LiftScalar(x, f, df);
}

template <class S>
S SmoothStep(const S& x, double eps) {
  const double u = ValueOf(x) / eps;
  const double s = u > 0 ? 1.0 / (1.0 + std::exp(-u)) : std::exp(u) / (1.0 + std::exp(u));
  return LiftScalar(x, s, s * (1.0 - s) / eps);
}

template <class S>
S SmoothSign(const S& x, double eps) {
  const double th = std::tanh(ValueOf(x) / eps);
  return LiftScalar(x, th, (1.0 - th * th) / eps);
}

/// x^n for x > 0 (n ≥ 1), the contact laws' power.
template <class S>
S PositivePower(const S& x, double n) {
  const double v = ValueOf(x);
  if (n == 1.0) return x;
  const double f = std::pow(v, n);
  return LiftScalar(x, f, v > 0 ? n * f / v : 0.0);
}

}  // namespace shotdyn
