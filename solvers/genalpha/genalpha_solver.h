#pragma once
// "genalpha": generalised-α for the first-order system F(t, y, y') = 0 (Jansen, Whiting &
// Hulbert 2000, the first-order counterpart of Chung & Hulbert 1993), fixed step h:
//
//   α_m = ½ (3 − ρ∞)/(1 + ρ∞),   α_f = 1/(1 + ρ∞),   γ = ½ + α_m − α_f,
//   y_{n+1}   = y_n + h y'_n + h γ (y'_{n+1} − y'_n),
//   y_{n+α_f} = y_n + α_f (y_{n+1} − y_n),   y'_{n+α_m} = y'_n + α_m (y'_{n+1} − y'_n),
//   F(t_n + α_f h, y_{n+α_f}, y'_{n+α_m}) = 0   solved for y'_{n+1} by Newton.
//
// Second order for any ρ∞ in [0, 1] (γ as above), unconditionally stable for linear
// problems, with high-frequency dissipation set by ρ∞ (the spectral radius as hω → ∞).
// The Newton matrix is α_f γ h (∂F/∂y + cj ∂F/∂y') with cj = α_m / (α_f γ h): the system's
// own Jacobian on its fixed CSC pattern, factored by KLU and reused across steps while
// Newton converges. Algebraic components (multipliers) are unknowns like the others: their
// y' is an auxiliary variable that never enters F, and they act through F at t_{n+α_f}.
// Initial multipliers and y'_0 are made consistent (F(t0, y0, y'0) = 0) before the first step.
//
// Options read: rtol and the absolute tolerances (Newton convergence only: there is no
// error estimate with a fixed step), rho_infinity, fixed_step_s (> 0, required),
// max_steps, max_wall_time_s, interrupt, compute_initial_conditions. Not read: max_order,
// initial_step_s, max_step_s.

#include <span>
#include <string>

#include "lib/solve/solver.h"

namespace shotdyn {

class GenAlphaSolver final : public Solver {
 public:
  /// Throws std::invalid_argument if an option is out of range (SolverOptions::IsValid:
  /// tolerances, rho_infinity outside [0, 1], a negative fixed_step_s, max_steps ≤ 0).
  explicit GenAlphaSolver(const SolverOptions& options);

  [[nodiscard]] static const std::string& Name();
  [[nodiscard]] const SolverOptions& Options() const { return options_; }

  /// Refuses every system while fixed_step_s is 0 (no adaptive step control yet).
  [[nodiscard]] std::string Refusal(const DaeSystem& system) const override;

  /// Throws std::invalid_argument on inconsistent inputs or when Refusal() is not empty. The
  /// stepping itself (state, Newton, step cuts, outputs) is one GenAlphaRun per call.
  [[nodiscard]] SolverSummary Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                    std::span<const double> yp0, std::span<const double> output_times,
                                    const OutputObserver& observer) override;

 private:
  SolverOptions options_;
};

}  // namespace shotdyn
