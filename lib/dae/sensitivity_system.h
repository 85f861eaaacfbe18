#pragma once
// Forward sensitivities of a residual DAE with parameters p:
//
//   F(t, y, y'; p) = 0,   s_i = ∂y/∂p_i,
//   (∂F/∂y) s_i + (∂F/∂y') s'_i + ∂F/∂p_i = 0   (the sensitivity residual, one per p_i).
//
// The sensitivity equations share the state's Newton matrix J = ∂F/∂y + cj ∂F/∂y', so an
// implicit solver (IDAS) integrates them with the factorisation it already has.

#include <span>

#include "lib/dae/dae_system.h"

namespace shotdyn {

class SensitivitySystem {
 public:
  virtual ~SensitivitySystem() = default;

  /// The DAE whose solution is differentiated.
  [[nodiscard]] virtual const DaeSystem& System() const = 0;
  [[nodiscard]] virtual int ParameterCount() const = 0;
  /// Typical magnitude |p_i| (> 0): the solver's scale for s_i's tolerances (IDAS pbar).
  [[nodiscard]] virtual double ParameterScale(int i) const = 0;
  /// s_i(t0) = ∂y0/∂p_i and a guess of s'_i(t0); a solver with an initial-condition step
  /// makes s'_i (and the algebraic s_i) consistent.
  virtual void InitialSensitivity(int i, double t0, std::span<double> s0, std::span<double> sp0) const = 0;
  /// out[i] = (∂F/∂y) s[i] + (∂F/∂y') sp[i] + ∂F/∂p_i at (t, y, y') for every parameter.
  /// `residual`: F(t, y, y') where the caller has it (IDAS passes it: it evaluates F at the
  /// corrected state before the sensitivities' corrector, bitwise the model's residual
  /// there), so an implementation need not evaluate it again; empty otherwise.
  /// Not thread-safe (implementations keep scratch storage).
  [[nodiscard]] virtual EvalStatus SensitivityResidual(double t, std::span<const double> y,
                                                       std::span<const double> yp,
                                                       std::span<const double> residual,
                                                       std::span<const std::span<const double>> s,
                                                       std::span<const std::span<const double>> sp,
                                                       std::span<const std::span<double>> out) const = 0;
};

}  // namespace shotdyn
