#pragma once
// "arkode-dopri5": explicit Runge–Kutta, Dormand–Prince 5(4) with FSAL and embedded error
// estimate (SUNDIALS ARKODE ERKStep, ARKODE_DORMAND_PRINCE_7_4_5), variable step, on the ODE
// form of the model
//
//   y' = f(t, y) = −F(t, y, 0) / D,
//
// where D = ∂F/∂y' is the system's constant rate diagonal (DaeSystem::RateDiagonal). The
// paper solved its model with a "modified Runge–Kutta"; this is what shot-dynamics codes use
// today. No Jacobian and no linear algebra, but the step is bounded by stability:
// h ≈ 3 / ω_max of the stiffest (unresolved) mode. Refuses systems with algebraic
// components or without a rate diagonal. SolverOptions::max_order does not apply.

#include <span>
#include <string>

#include "lib/solve/solver.h"

namespace shotdyn {

class ArkodeSolver final : public Solver {
 public:
  /// Throws std::invalid_argument if an option is out of range (as IdaSolver).
  explicit ArkodeSolver(const SolverOptions& options);

  [[nodiscard]] static const std::string& Name();
  [[nodiscard]] const SolverOptions& Options() const { return options_; }

  [[nodiscard]] std::string Refusal(const DaeSystem& system) const override;

  /// Throws std::invalid_argument on inconsistent inputs or a system Refusal() rejects.
  [[nodiscard]] SolverSummary Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                    std::span<const double> yp0, std::span<const double> output_times,
                                    const OutputObserver& observer) override;

 private:
  SolverOptions options_;
};

}  // namespace shotdyn
