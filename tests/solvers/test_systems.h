#pragma once
// Small DAE systems with closed-form answers, written for the solver tests only.
// Each states its equations; the references (closed forms, elliptic period) are
// computed here independently of the code under test.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/sparse/csc_pattern.h"

namespace shotdyn::test {

/// m uncoupled damped oscillators  x_i'' + 2 ζ ω_i x_i' + ω_i² x_i = 0  in first-order
/// residual form. Layout y = [x_0 … x_{m-1}, v_0 … v_{m-1}] so the pattern is not a
/// plain band:  F_i = x_i' − v_i,   F_{m+i} = v_i' + 2 ζ ω_i v_i + ω_i² x_i.
class OscillatorBank : public DaeSystem {
 public:
  OscillatorBank(std::vector<double> omega_rad_s, double zeta, std::vector<double> x0_m, std::vector<double> v0_m_s)
      : omega_(std::move(omega_rad_s)), zeta_(zeta), x0_(std::move(x0_m)), v0_(std::move(v0_m_s)) {
    const auto m = static_cast<CscPattern::Index>(omega_.size());
    kinds_.assign(omega_.size(), ComponentKind::kPosition);
    kinds_.insert(kinds_.end(), omega_.size(), ComponentKind::kVelocity);
    PatternBuilder builder(2 * m);
    for (CscPattern::Index i = 0; i < m; ++i) {
      builder.Add(i, i);
      builder.Add(i, m + i);
      builder.Add(m + i, i);
      builder.Add(m + i, m + i);
    }
    pattern_ = builder.Build();
    for (CscPattern::Index i = 0; i < m; ++i)
      index_.push_back({pattern_.At(i, i), pattern_.At(i, m + i), pattern_.At(m + i, i), pattern_.At(m + i, m + i)});
  }

  [[nodiscard]] int Size() const override { return 2 * M(); }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return kinds_; }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return pattern_; }
  void InitialState(double /*t0*/, std::span<double> y0, std::span<double> yp0) const override {
    const auto m = static_cast<size_t>(M());
    for (size_t i = 0; i < m; ++i) {
      y0[i] = x0_[i];
      y0[m + i] = v0_[i];
      yp0[i] = v0_[i];
      yp0[m + i] = -2.0 * zeta_ * omega_[i] * v0_[i] - omega_[i] * omega_[i] * x0_[i];
    }
  }

  [[nodiscard]] int M() const { return static_cast<int>(omega_.size()); }

  /// ∂F/∂y' = I: the ODE form is y' = −F(t, y, 0).
  bool RateDiagonal(std::span<double> d) const override {
    std::fill(d.begin(), d.end(), 1.0);
    return true;
  }

  /// Closed form of oscillator i (underdamped, ζ < 1):
  ///   x = e^{−ζωt} (x₀ cos ω_d t + (v₀ + ζω x₀)/ω_d sin ω_d t),  ω_d = ω√(1−ζ²).
  [[nodiscard]] std::array<double, 2> Exact(int i, double t) const {
    const auto k = static_cast<size_t>(i);
    const double a = zeta_ * omega_[k];
    const double wd = omega_[k] * std::sqrt(1.0 - zeta_ * zeta_);
    const double c1 = x0_[k];
    const double c2 = (v0_[k] + a * x0_[k]) / wd;
    const double e = std::exp(-a * t);
    const double c = std::cos(wd * t);
    const double s = std::sin(wd * t);
    return {e * (c1 * c + c2 * s), e * ((-a * c1 + wd * c2) * c + (-a * c2 - wd * c1) * s)};
  }

 protected:
  EvalStatus DoResidual(double /*t*/, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override {
    const auto m = static_cast<size_t>(M());
    for (size_t i = 0; i < m; ++i) {
      r[i] = yp[i] - y[m + i];
      r[m + i] = yp[m + i] + 2.0 * zeta_ * omega_[i] * y[m + i] + omega_[i] * omega_[i] * y[i];
    }
    return EvalStatus::kOk;
  }
  EvalStatus DoJacobian(double /*t*/, std::span<const double> /*y*/, std::span<const double> /*yp*/, double cj,
                        std::span<double> values) const override {
    for (size_t i = 0; i < omega_.size(); ++i) {
      const auto& k = index_[i];
      values[static_cast<size_t>(k[0])] = cj;
      values[static_cast<size_t>(k[1])] = -1.0;
      values[static_cast<size_t>(k[2])] = omega_[i] * omega_[i];
      values[static_cast<size_t>(k[3])] = cj + 2.0 * zeta_ * omega_[i];
    }
    return EvalStatus::kOk;
  }

 private:
  std::vector<double> omega_;
  double zeta_;
  std::vector<double> x0_;
  std::vector<double> v0_;
  std::vector<ComponentKind> kinds_;
  CscPattern pattern_;
  std::vector<std::array<CscPattern::Index, 4>> index_;  // (x,x) (x,v) (v,x) (v,v)
};

/// Planar pendulum: point mass m on a massless rod of length L, gravity −g ŷ, in the
/// stabilised index-2 (Gear–Gupta–Leimkuhler) form with g(q) = x² + y² − L², G = ∂g/∂q = [2x, 2y]:
///   q' = v − Gᵀμ,   m v' = −m g ŷ − Gᵀλ,   g(q) = 0,   G v = 0.
/// y = [x, y, vx, vy, λ, μ]; λ and μ are algebraic (kMultiplier). On the exact solution μ = 0.
class GglPendulum : public DaeSystem {
 public:
  GglPendulum(double length_m, double mass_kg, double gravity_m_s2, double theta0_rad)
      : l_(length_m), m_(mass_kg), g_(gravity_m_s2), theta0_(theta0_rad) {
    kinds_ = {ComponentKind::kPosition, ComponentKind::kPosition, ComponentKind::kVelocity,
              ComponentKind::kVelocity, ComponentKind::kMultiplier, ComponentKind::kMultiplier};
    PatternBuilder b(6);
    for (auto [r, c] : kEntries) b.Add(r, c);
    pattern_ = b.Build();
    for (size_t k = 0; k < kEntries.size(); ++k) index_[k] = static_cast<size_t>(pattern_.At(kEntries[k].first, kEntries[k].second));
  }

  [[nodiscard]] int Size() const override { return 6; }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return kinds_; }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return pattern_; }

  /// Released from rest at angle θ₀ from the downward vertical. Consistent values:
  /// differentiating G v = 0 once more with v = 0 gives q·v' = 0, i.e. λ = m g cos θ₀ / (2L).
  void InitialState(double /*t0*/, std::span<double> y0, std::span<double> yp0) const override {
    const double x = l_ * std::sin(theta0_);
    const double y = -l_ * std::cos(theta0_);
    const double lambda = m_ * g_ * std::cos(theta0_) / (2.0 * l_);
    const double values[6] = {x, y, 0.0, 0.0, lambda, 0.0};
    const double rates[6] = {0.0, 0.0, -2.0 * x * lambda / m_, -g_ - 2.0 * y * lambda / m_, 0.0, 0.0};
    std::copy(std::begin(values), std::end(values), y0.begin());
    std::copy(std::begin(rates), std::end(rates), yp0.begin());
  }

  /// ∂F/∂y' = diag(1, 1, m, m, 0, 0): constant, zero on the multipliers.
  bool RateDiagonal(std::span<double> d) const override {
    const double values[6] = {1.0, 1.0, m_, m_, 0.0, 0.0};
    std::copy(std::begin(values), std::end(values), d.begin());
    return true;
  }

  [[nodiscard]] double Energy(std::span<const double> y) const {
    return 0.5 * m_ * (y[2] * y[2] + y[3] * y[3]) + m_ * g_ * y[1];
  }
  [[nodiscard]] double Constraint(std::span<const double> y) const { return y[0] * y[0] + y[1] * y[1] - l_ * l_; }

 protected:
  EvalStatus DoResidual(double /*t*/, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override {
    const double x = y[0], z = y[1], vx = y[2], vz = y[3], lambda = y[4], mu = y[5];
    r[0] = yp[0] - vx + 2.0 * x * mu;
    r[1] = yp[1] - vz + 2.0 * z * mu;
    r[2] = m_ * yp[2] + 2.0 * x * lambda;
    r[3] = m_ * yp[3] + m_ * g_ + 2.0 * z * lambda;
    r[4] = x * x + z * z - l_ * l_;
    r[5] = 2.0 * x * vx + 2.0 * z * vz;
    return EvalStatus::kOk;
  }
  EvalStatus DoJacobian(double /*t*/, std::span<const double> y, std::span<const double> /*yp*/, double cj,
                        std::span<double> v) const override {
    const double x = y[0], z = y[1], vx = y[2], vz = y[3], lambda = y[4], mu = y[5];
    const double d[kEntries.size()] = {
        cj + 2.0 * mu, -1.0, 2.0 * x,           // row 0: x, vx, μ
        cj + 2.0 * mu, -1.0, 2.0 * z,           // row 1: y, vy, μ
        2.0 * lambda, m_ * cj, 2.0 * x,         // row 2: x, vx, λ
        2.0 * lambda, m_ * cj, 2.0 * z,         // row 3: y, vy, λ
        2.0 * x, 2.0 * z,                       // row 4: x, y
        2.0 * vx, 2.0 * vz, 2.0 * x, 2.0 * z};  // row 5: x, y, vx, vy
    for (size_t k = 0; k < kEntries.size(); ++k) v[index_[k]] = d[k];
    return EvalStatus::kOk;
  }

 private:
  // (row, column) of every non-zero, in the order DoJacobian lists the derivatives.
  static constexpr std::array<std::pair<CscPattern::Index, CscPattern::Index>, 18> kEntries{{
      {0, 0}, {0, 2}, {0, 5}, {1, 1}, {1, 3}, {1, 5}, {2, 0}, {2, 2}, {2, 4},
      {3, 1}, {3, 3}, {3, 4}, {4, 0}, {4, 1}, {5, 0}, {5, 1}, {5, 2}, {5, 3}}};
  double l_, m_, g_, theta0_;
  std::vector<ComponentKind> kinds_;
  CscPattern pattern_;
  std::array<size_t, kEntries.size()> index_{};
};

/// One undamped oscillator (ω = 2π rad/s, x₀ = 1 m) that misbehaves from the first
/// evaluation with t > t_fail_s on, whatever t later calls use: a latched fault, so
/// "recoverable" really is recoverable forever and cutting the step cannot escape it.
/// (The latch is the only mutable state; it is test-only and single-threaded.)
class FaultyOscillator : public OscillatorBank {
 public:
  enum class Fault { kFatal, kRecoverableForever, kNaN, kResidualThrows, kJacobianThrows, kJacobianFatal };
  FaultyOscillator(Fault fault, double t_fail_s)
      : OscillatorBank({2.0 * std::numbers::pi}, 0.0, {1.0}, {0.0}), fault_(fault), t_fail_(t_fail_s) {}

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override {
    const EvalStatus status = OscillatorBank::DoResidual(t, y, yp, r);
    if (!Tripped(t)) return status;
    switch (fault_) {
      case Fault::kFatal: return EvalStatus::kFatal;
      case Fault::kRecoverableForever: return EvalStatus::kRecoverable;
      case Fault::kNaN: r[0] = std::numeric_limits<double>::quiet_NaN(); return EvalStatus::kOk;
      case Fault::kResidualThrows: throw std::runtime_error("test residual exploded");
      case Fault::kJacobianThrows:
      case Fault::kJacobianFatal: break;
    }
    return status;
  }
  EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values) const override {
    if (Tripped(t) && fault_ == Fault::kJacobianThrows) throw std::runtime_error("test Jacobian exploded");
    if (Tripped(t) && fault_ == Fault::kJacobianFatal) return EvalStatus::kFatal;
    return OscillatorBank::DoJacobian(t, y, yp, cj, values);
  }

 private:
  bool Tripped(double t) const {
    if (t > t_fail_) tripped_ = true;
    return tripped_;
  }
  Fault fault_;
  double t_fail_;
  mutable bool tripped_ = false;
};

}  // namespace shotdyn::test
