#pragma once
// One run of a SUNDIALS integrator of the ODE form y' = −F(t, y, 0)/D that is driven one
// internal step per call (cvode-klu, arkode-dopri5): the part of Solve that does not depend
// on the integrator. That is the input checks and the ODE form, the context and the y, y'
// vectors, the callback data, the loop over the output times (stop time, one step per call
// with the step budget, wall clock and interrupt checked before each, y' by interpolation,
// the observer) and the summary's closing. The solver itself creates and configures its
// integrator memory (and linear solver) between construction and Integrate, and hands the
// loop its C functions as OneStepCalls. Private to solvers/.

#include <nvector/nvector_serial.h>

#include <span>
#include <string>

#include "lib/dae/dae_system.h"
#include "lib/solve/solver.h"
#include "solvers/common/ode_callbacks.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn::ode_form_run {

/// The integrator's own C functions and codes the run needs; each function takes the
/// integrator memory first, with the signatures CVODE and ARKODE's ERKStep share.
struct OneStepCalls {
  int (*set_stop_time)(void* memory, sunrealtype t_stop);
  const char* set_stop_time_name;
  int (*get_num_steps)(void* memory, long int* steps);
  /// Advances toward t_out; with `one_step` as the task, by one internal step.
  int (*step)(void* memory, sunrealtype t_out, N_Vector y, sunrealtype* t_returned, int task);
  const char* step_name;
  int one_step;      ///< CV_ONE_STEP, ARK_ONE_STEP
  int tstop_return;  ///< what `step` returns on reaching the stop time: CV_TSTOP_RETURN, ARK_TSTOP_RETURN
  /// The k-th derivative of the interpolant at t.
  int (*get_dky)(void* memory, sunrealtype t, int k, N_Vector dky);
  const char* get_dky_name;
  char* (*get_return_flag_name)(long int flag);
  /// The summary's reason for a negative return of `step`.
  TerminationReason (*reason_for)(int flag);
  /// Fills the summary's counters and last order and step.
  void (*collect_statistics)(void* memory, SolverSummary& summary);
};

class OdeFormRun {
 public:
  /// Starts the wall clock, checks the inputs (solver_support::ValidateProblem) and builds
  /// the ODE form: throws std::invalid_argument as Solver::Solve does, also for a system
  /// that OdeFormRefusal(system, solver) refuses. `calls`, `options` and `system` must
  /// outlive the run.
  OdeFormRun(const OneStepCalls& calls, const std::string& solver, const SolverOptions& options,
             const DaeSystem& system, double t0, std::span<const double> y0, std::span<const double> output_times);
  OdeFormRun(const OdeFormRun&) = delete;
  OdeFormRun& operator=(const OdeFormRun&) = delete;

  /// Creates the context and the vectors y = y0 and y'. Throws sundials::SundialsError.
  void CreateVectors();
  [[nodiscard]] const sundials::Context& Context() const { return context_; }
  [[nodiscard]] N_Vector Y() const { return y_.Get(); }
  /// Absolute tolerances by component kind (an ODE form has no multipliers). Throws
  /// sundials::SundialsError.
  [[nodiscard]] sundials::Vector MakeToleranceVector() const;
  /// user_data of the callbacks in ode_callbacks.h.
  [[nodiscard]] ode_callbacks::CallbackData* CallbackData() { return &data_; }
  /// eh_data of sundials::ErrorHandlerCallback.
  [[nodiscard]] sundials::CallbackDiagnostics* Diagnostics() { return &data_.diagnostics; }

  /// Ends the run for `reason`: the integrator's statistics (when `memory` is not null), the
  /// message "<solver>: <what>" with the diagnostics of a failure, the wall time.
  [[nodiscard]] SolverSummary Finish(TerminationReason reason, const std::string& what, void* memory);

  /// Calls `observer` at t0 (with y' = f(t0, y0)) and at every output time, integrating one
  /// internal step per call on `memory` (created and configured on Context() and Y()), and
  /// returns the finished summary.
  [[nodiscard]] SolverSummary Integrate(void* memory, const OutputObserver& observer);

 private:
  [[nodiscard]] std::string FlagName(int flag) const;

  const OneStepCalls& calls_;
  const SolverOptions& options_;
  const DaeSystem& system_;
  double t0_;
  std::span<const double> y0_;
  std::span<const double> output_times_;
  // Initialisation order: the limits first, so that the wall time covers the input checks,
  // then the checks and the ODE form.
  solver_support::RunLimits limits_;
  solver_support::OdeForm ode_;
  size_t size_;
  SolverSummary summary_;
  ode_callbacks::CallbackData data_;
  // Released in reverse: the vectors, then the context (the integrator memory, owned by the
  // solver and declared after the run, is released before all of them).
  sundials::Context context_;
  sundials::Vector y_;
  sundials::Vector yp_;
};

}  // namespace shotdyn::ode_form_run
