#pragma once
// "cvode-klu": variable-order, variable-step BDF (SUNDIALS CVODE) with Newton iteration and
// the KLU sparse direct solver, on the ODE form of the model
//
//   y' = f(t, y) = −F(t, y, 0) / D,   ∂f/∂y = −D⁻¹ (∂F/∂y + 0·∂F/∂y'),
//
// where D = ∂F/∂y' is the system's constant rate diagonal (DaeSystem::RateDiagonal; the
// lumped mass makes it diagonal). The Jacobian is the DAE's, with cj = 0, on the same CSC
// pattern. Refuses systems with algebraic components or without a rate diagonal.

#include <span>
#include <string>

#include "lib/solve/solver.h"

namespace shotdyn {

class CvodeSolver final : public Solver {
 public:
  /// Throws std::invalid_argument if an option is out of range (as IdaSolver).
  explicit CvodeSolver(const SolverOptions& options);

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
