#pragma once
// Variable-order, variable-step BDF integration of F(t, y, y') = 0 with SUNDIALS IDA.
// Two linear solvers for the Newton iteration matrix J = ∂F/∂y + cj ∂F/∂y':
//   "ida-klu"   CSC sparse matrix, KLU direct solver (symbolic analysis once per run);
//   "ida-dense" dense matrix, LU with partial pivoting: the baseline without sparsity.
// Both take the exact Jacobian from DaeSystem::Jacobian. SUNDIALS types stay in the .cpp.

#include <span>
#include <string>
#include <utility>

#include "lib/solve/solver.h"
#include "solvers/ida/ida_sensitivity.h"

namespace shotdyn {

enum class IdaLinearSolverKind { kKlu, kDense };

class IdaSolver final : public Solver {
 public:
  /// Throws std::invalid_argument if an option is out of range (rtol ≤ 0, an
  /// absolute tolerance ≤ 0, max_order outside 1..5, klu_ordering outside 0..2,
  /// max_steps ≤ 0, negative steps or a negative max_wall_time_s): the checks every
  /// solver makes, solver_support::ValidateCommonOptions.
  IdaSolver(IdaLinearSolverKind kind, const SolverOptions& options);

  /// "ida-klu" or "ida-dense".
  [[nodiscard]] const std::string& Name() const { return name_; }
  [[nodiscard]] const SolverOptions& Options() const { return options_; }

  /// Throws std::invalid_argument on inconsistent sizes or output times that are
  /// empty, not strictly increasing or not after t0. Numerical and SUNDIALS set-up
  /// failures are reported in the summary, not thrown.
  [[nodiscard]] SolverSummary Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                    std::span<const double> yp0, std::span<const double> output_times,
                                    const OutputObserver& observer) override;

  /// Integrates the forward sensitivities of `request.system` too (IDAS) in the next
  /// Solve calls, handing them to `request.observer`; the system solved must be
  /// request.system->System(). A default request turns them off.
  void RequestSensitivities(SensitivityRequest request) { sensitivity_ = std::move(request); }

 private:
  IdaLinearSolverKind kind_;
  SolverOptions options_;
  std::string name_;
  SensitivityRequest sensitivity_;
};

}  // namespace shotdyn
