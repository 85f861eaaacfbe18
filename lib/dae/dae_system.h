#pragma once
// The one interface between physics and integrators: a residual DAE
//
//   F(t, y, y') = 0,
//
// with a sparse iteration matrix  J = ∂F/∂y + cj ∂F/∂y'  on a CSC pattern that
// is fixed for the whole run. Every model implements it; every solver consumes it.

#include <span>
#include <string>
#include <vector>

#include "lib/sparse/csc_pattern.h"

namespace shotdyn {

/// Status a residual or Jacobian evaluation returns, mapped by the solvers onto
/// SUNDIALS' convention (0 ok, > 0 recoverable so the step is cut, < 0 fatal).
enum class EvalStatus { kOk = 0, kRecoverable = 1, kFatal = -1 };

/// What kind of quantity a state component is, so a solver can give it a
/// tolerance in the right unit (m, rad, m/s, rad/s, or a dimensionless
/// quaternion component, J for an appended work state of the energy audit) and leave
/// algebraic multipliers out of its error test.
enum class ComponentKind { kPosition, kVelocity, kOrientation, kAngularVelocity, kMultiplier, kEnergy };

class DaeSystem {
 public:
  virtual ~DaeSystem() = default;

  /// Number of equations = number of unknowns.
  [[nodiscard]] virtual int Size() const = 0;

  /// Kind of every component (size Size()). kMultiplier components are algebraic.
  [[nodiscard]] virtual const std::vector<ComponentKind>& Kinds() const = 0;

  /// True where the component is algebraic (its derivative does not appear).
  [[nodiscard]] bool IsAlgebraic(int i) const { return Kinds()[static_cast<size_t>(i)] == ComponentKind::kMultiplier; }
  [[nodiscard]] bool HasAlgebraic() const;

  /// The CSC pattern of ∂F/∂y + cj ∂F/∂y' (union of both), fixed for the run.
  [[nodiscard]] virtual const CscPattern& JacobianPattern() const = 0;

  /// r = F(t, y, yp). All spans have length Size(). Must not allocate.
  [[nodiscard]] EvalStatus Residual(double t, std::span<const double> y, std::span<const double> yp,
                                    std::span<double> r) const;

  /// values[k] = (∂F/∂y + cj ∂F/∂y') at the k-th non-zero of JacobianPattern().
  [[nodiscard]] EvalStatus Jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                                    std::span<double> values) const;

  /// Consistent initial state (y0, yp0) at t0 for the differential components;
  /// algebraic components may be left as guesses for the solver's IC computation.
  virtual void InitialState(double t0, std::span<double> y0, std::span<double> yp0) const = 0;

  /// ∂F/∂y' when it is a constant diagonal D (a system written D y' = g(t, y), D = 0 on
  /// algebraic components): fills d (length Size()) and returns true; false otherwise.
  /// Where it is true and there are no algebraic components, the ODE form is
  /// y' = −F(t, y, 0) / D, with ∂y'/∂y = −D⁻¹ ∂F/∂y (Jacobian with cj = 0), so ODE and
  /// explicit integrators run the same model without a second implementation.
  virtual bool RateDiagonal(std::span<double> d) const;

  /// Optional human-readable name of component i, for diagnostics.
  [[nodiscard]] virtual std::string ComponentName(int i) const;

 protected:
  virtual EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                                std::span<double> r) const = 0;
  virtual EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                                std::span<double> values) const = 0;
};

}  // namespace shotdyn
