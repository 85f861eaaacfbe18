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
// verifies the affinity it relies on with a third copy at p_i + 2Δ_i on disturbed states (a
// small and a ten times larger disturbance, so that bands with a clearance touch, at t0 and
// at the given check times) and throws NotAffineError naming the parameter when it does not
// hold at one of them, or when the residual depends on the parameter at none, so a
// parameter that enters nonlinearly (a Poisson ratio, a bow, a clearance) is refused, never
// approximated.
//
// The state part of the sensitivity residual, (∂F/∂y) s + (∂F/∂y') s', is by default the
// directional derivative of the residual along (s, s') by a scaled central difference
//
//   (F(y + h s, y' + h s') − F(y − h s, y' − h s')) / 2h,
//
// (with the exact D s' instead of the y' direction where ∂F/∂y' is RateDiagonal's constant
// D): two residuals a parameter instead of the model's full AD Jacobian (≈ 35 residuals'
// worth at 12 elements, ≈ 170 at 160 + 48). h makes the largest component of h s 1e-3 of
// its own scale |y_j| + a_kind (why 1e-3, measured: kCentralStep in the .cpp): the launch
// derivatives then agree with the exact product's within 1e-5 relative. It is the
// sensitivity of the state, not a difference of runs, and ∂F/∂p stays the exact secant
// above. The exact product (∂F/∂y from Jacobian(cj = 0), ∂F/∂y' from RateDiagonal or
// Jacobian(1) − Jacobian(0)) remains as JacobianActionMethod::kJacobian, and a forward
// difference (one residual a parameter) as kForwardDifference; their measured cost and
// accuracy: docs/solvers.md.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// How the state part (∂F/∂y) s + (∂F/∂y') s' of the sensitivity residual is evaluated.
enum class JacobianActionMethod {
  kCentralDifference,  ///< directional central difference of F along (s, s'): 2 residuals a parameter
  kForwardDifference,  ///< (F(y + h s, …) − F(y, y')) / h: 1 residual a parameter, O(h) truncation
  kJacobian,           ///< the model's exact sparse Jacobian (one per new (t, y, y')) times (s, s')
};

/// "central", "forward", "jacobian"; false for another name.
[[nodiscard]] bool ParseJacobianActionMethod(std::string_view name, JacobianActionMethod& method);
[[nodiscard]] const char* JacobianActionMethodName(JacobianActionMethod method);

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
  /// `check_times`: further times (besides t0) at which the residual's affinity is checked,
  /// e.g. when a load that depends on the parameter is still off at t0 (a pressure's peak).
  AffineSensitivity(const DaeSystem& base, std::vector<AffineParameter> parameters, double t0,
                    JacobianActionMethod method = JacobianActionMethod::kCentralDifference,
                    std::vector<double> check_times = {});
  ~AffineSensitivity() override;

  [[nodiscard]] const DaeSystem& System() const override { return base_; }
  [[nodiscard]] int ParameterCount() const override { return static_cast<int>(parameters_.size()); }
  [[nodiscard]] double ParameterScale(int i) const override;
  [[nodiscard]] const AffineParameter& Parameter(int i) const { return parameters_[static_cast<size_t>(i)]; }
  void InitialSensitivity(int i, double t0, std::span<double> s0, std::span<double> sp0) const override;
  [[nodiscard]] EvalStatus SensitivityResidual(double t, std::span<const double> y, std::span<const double> yp,
                                               std::span<const double> residual,
                                               std::span<const std::span<const double>> s,
                                               std::span<const std::span<const double>> sp,
                                               std::span<const std::span<double>> out) const override;

  /// ∂F/∂p_i at (t, y, y') into `out` (the piece the unit tests check on its own).
  [[nodiscard]] EvalStatus ParameterDerivative(int i, double t, std::span<const double> y, std::span<const double> yp,
                                               std::span<double> out) const;
  [[nodiscard]] JacobianActionMethod Method() const { return method_; }
  /// Jacobians evaluated for the sensitivity residual (kJacobian only), and reused at an
  /// unchanged (t, y, y').
  [[nodiscard]] long JacobianEvaluations() const { return jacobian_evaluations_; }
  [[nodiscard]] long JacobianReuses() const { return jacobian_reuses_; }
  /// Residual evaluations made for the sensitivity residual (differences and ∂F/∂p).
  [[nodiscard]] long ResidualEvaluations() const { return residual_evaluations_; }
  /// (∂F/∂y) s + (∂F/∂y') s' at (t, y, y'), by Method().
  [[nodiscard]] EvalStatus JacobianAction(double t, std::span<const double> y, std::span<const double> yp,
                                          std::span<const double> s, std::span<const double> sp,
                                          std::span<double> out) const;

 private:
  void CheckAffine(const AffineParameter& p, double t0, const std::vector<double>& check_times) const;
  [[nodiscard]] EvalStatus EvaluateJacobians(double t, std::span<const double> y, std::span<const double> yp) const;
  void Multiply(std::span<const double> s, std::span<const double> sp, std::span<double> out) const;
  /// r_base_ and every dfdp_[i] at (t, y, y'), kept while IDAS' staggered corrector stays there;
  /// r_base_ is `residual` where given (F at (t, y, y')), else evaluated.
  [[nodiscard]] EvalStatus EvaluateParameterDerivatives(double t, std::span<const double> y,
                                                        std::span<const double> yp,
                                                        std::span<const double> residual = {}) const;
  [[nodiscard]] EvalStatus DirectionalDifference(double t, std::span<const double> y, std::span<const double> yp,
                                                 std::span<const double> s, std::span<const double> sp,
                                                 std::span<double> out) const;

  const DaeSystem& base_;
  std::vector<AffineParameter> parameters_;
  JacobianActionMethod method_;
  bool has_rate_diagonal_ = false;
  std::vector<double> rate_diagonal_;
  // Scratch (mutable: evaluations are const, as DaeSystem's are).
  mutable std::vector<double> jac_y_, jac_yp_, jac_one_, r_base_, r_shifted_;
  mutable bool jacobian_valid_ = false;
  mutable double jacobian_t_ = 0.0;
  mutable std::vector<double> jacobian_y_, jacobian_yp_;
  mutable long jacobian_evaluations_ = 0, jacobian_reuses_ = 0, residual_evaluations_ = 0;
  mutable std::vector<double> y_plus_, yp_plus_, r_plus_, r_minus_;
  mutable std::vector<std::vector<double>> dfdp_;  // ∂F/∂p_i at the cached (t, y, y')
  mutable bool derivatives_valid_ = false;
  mutable double derivatives_t_ = 0.0;
  mutable std::vector<double> derivatives_y_, derivatives_yp_;
};

}  // namespace shotdyn
