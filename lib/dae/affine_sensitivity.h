#pragma once
// Sensitivities to parameters in which the residual is affine,
//
//   F(t, y, y'; p) = F0(t, y, y') + p G(t, y, y')   (each p_i on its own),
//
// e.g. a part's Young's modulus at fixed Poisson ratio (the element's internal force
// Bᵀ K_l d is linear in E: EA, GJ, EI scale with it and Φ = 12EI/(κGAl²) does not change),
// a density (mass and inertia terms) or a pressure scale. A copy of the system built at
// p_i + Δ_i then gives the parameter derivative exactly:
//
//   ∂F/∂p_i = G = (F(p + Δ_i e_i) − F(p)) / Δ_i,
//
// the secant of an affine function being its derivative (no truncation error, only
// rounding; Δ_i = p_i keeps that at the level of F's own rounding). The constructor
// verifies the affinity it relies on with a third copy at p_i + 2Δ_i on a disturbed state
// and throws NotAffineError naming the parameter when it does not hold, so a parameter that
// enters nonlinearly (a Poisson ratio, a bow, a clearance) is refused, never approximated.
//
// The state part of the sensitivity residual, (∂F/∂y) s + (∂F/∂y') s', is the system's
// exact sparse Jacobian times s: ∂F/∂y is Jacobian(cj = 0), and ∂F/∂y' is the constant
// diagonal of RateDiagonal where the system has one, Jacobian(1) − Jacobian(0) otherwise.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/dae/sensitivity_system.h"

namespace shotdyn {

/// A parameter whose residual is not affine (or whose initial state is not): `key` names it.
class NotAffineError : public std::invalid_argument {
 public:
  NotAffineError(std::string key, const std::string& what) : std::invalid_argument(what), key_(std::move(key)) {}
  [[nodiscard]] const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

struct AffineParameter {
  std::string key;       ///< name for messages and outputs, e.g. "part.rod.material.E"
  double value = 0.0;    ///< p_i of the base system
  double step = 0.0;     ///< Δ_i ≠ 0
  std::unique_ptr<const DaeSystem> shifted;        ///< the system at p_i + Δ_i
  std::unique_ptr<const DaeSystem> shifted_twice;  ///< at p_i + 2Δ_i: only for the affinity check
};

class AffineSensitivity final : public SensitivitySystem {
 public:
  /// Checks sizes, patterns and affinity at t0 (see above); throws NotAffineError or
  /// std::invalid_argument. The `shifted_twice` systems are released after the check.
  AffineSensitivity(const DaeSystem& base, std::vector<AffineParameter> parameters, double t0);
  ~AffineSensitivity() override;

  [[nodiscard]] const DaeSystem& System() const override { return base_; }
  [[nodiscard]] int ParameterCount() const override { return static_cast<int>(parameters_.size()); }
  [[nodiscard]] double ParameterScale(int i) const override;
  [[nodiscard]] const AffineParameter& Parameter(int i) const { return parameters_[static_cast<size_t>(i)]; }
  void InitialSensitivity(int i, double t0, std::span<double> s0, std::span<double> sp0) const override;
  [[nodiscard]] EvalStatus SensitivityResidual(double t, std::span<const double> y, std::span<const double> yp,
                                               std::span<const std::span<const double>> s,
                                               std::span<const std::span<const double>> sp,
                                               std::span<const std::span<double>> out) const override;

  /// ∂F/∂p_i at (t, y, y') into `out` (the piece the unit tests check on its own).
  [[nodiscard]] EvalStatus ParameterDerivative(int i, double t, std::span<const double> y, std::span<const double> yp,
                                               std::span<double> out) const;
  /// Jacobians evaluated for the sensitivity residual, and reused at an unchanged (t, y, y').
  [[nodiscard]] long JacobianEvaluations() const { return jacobian_evaluations_; }
  [[nodiscard]] long JacobianReuses() const { return jacobian_reuses_; }
  /// (∂F/∂y) s + (∂F/∂y') s' at (t, y, y').
  [[nodiscard]] EvalStatus JacobianAction(double t, std::span<const double> y, std::span<const double> yp,
                                          std::span<const double> s, std::span<const double> sp,
                                          std::span<double> out) const;

 private:
  void CheckAffine(const AffineParameter& p, double t0) const;
  [[nodiscard]] EvalStatus EvaluateJacobians(double t, std::span<const double> y, std::span<const double> yp) const;
  void Multiply(std::span<const double> s, std::span<const double> sp, std::span<double> out) const;

  const DaeSystem& base_;
  std::vector<AffineParameter> parameters_;
  bool has_rate_diagonal_ = false;
  std::vector<double> rate_diagonal_;
  // Scratch (mutable: evaluations are const, as DaeSystem's are).
  mutable std::vector<double> jac_y_, jac_yp_, jac_one_, r_base_, r_shifted_;
  mutable bool jacobian_valid_ = false;
  mutable double jacobian_t_ = 0.0;
  mutable std::vector<double> jacobian_y_, jacobian_yp_;
  mutable long jacobian_evaluations_ = 0, jacobian_reuses_ = 0;
};

}  // namespace shotdyn
