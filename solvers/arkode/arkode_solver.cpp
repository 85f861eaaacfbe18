#include "solvers/arkode/arkode_solver.h"

#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <string>

#include "solvers/common/ode_callbacks.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {
namespace {

using ode_callbacks::CallbackData;
using sundials::ConstView;
using sundials::View;
using solver_support::FormatDouble;

struct ErkStepMemoryDeleter {
  void operator()(void* memory) const noexcept { ERKStepFree(&memory); }
};
using ErkStepMemory = sundials::UniqueHandle<void*, ErkStepMemoryDeleter>;

// Dormand–Prince 5(4): the solution is propagated with the 5th-order weights.
constexpr int kMethodOrder = 5;

std::string FlagName(int flag) { return sundials::FlagName(ERKStepGetReturnFlagName, flag); }

TerminationReason ReasonFor(int flag) {
  switch (flag) {
    case ARK_TOO_MUCH_WORK: return TerminationReason::kTooMuchWork;
    case ARK_ERR_FAILURE: return TerminationReason::kErrorTestFailures;
    case ARK_RHSFUNC_FAIL:
    case ARK_FIRST_RHSFUNC_ERR:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_UNREC_RHSFUNC_ERR: return TerminationReason::kResidualFailure;
    default: return TerminationReason::kSetupFailure;  // ARK_TOO_MUCH_ACC, ARK_ILL_INPUT, ARK_MEM_FAIL, ...
  }
}

void CollectStatistics(void* erk, SolverSummary& summary) {
  ERKStepGetNumSteps(erk, &summary.steps);
  ERKStepGetNumRhsEvals(erk, &summary.residual_evaluations);
  ERKStepGetNumErrTestFails(erk, &summary.error_test_failures);
  ERKStepGetLastStep(erk, &summary.step_last_s);
  // Explicit: no Jacobian, no factorisation, no Newton iteration.
  summary.jacobian_evaluations = 0;
  summary.linear_setups = 0;
  summary.newton_iterations = 0;
  summary.convergence_failures = 0;
  summary.order_last = kMethodOrder;
}

}  // namespace

const std::string& ArkodeSolver::Name() {
  static const std::string name = "arkode-dopri5";
  return name;
}

ArkodeSolver::ArkodeSolver(const SolverOptions& options) : options_(options) {
  solver_support::ValidateCommonOptions(options);
}

std::string ArkodeSolver::Refusal(const DaeSystem& system) const {
  return solver_support::OdeFormRefusal(system, Name());
}

SolverSummary ArkodeSolver::Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                  std::span<const double> /*yp0*/, std::span<const double> output_times,
                                  const OutputObserver& observer) {
  const solver_support::RunLimits limits(options_);
  solver_support::ValidateProblem(system, t0, y0, y0, output_times);
  const solver_support::OdeForm ode(system, Name());  // throws if refused

  SolverSummary summary;
  summary.solver = Name();
  summary.t_reached_s = t0;

  const auto n = static_cast<sunindextype>(system.Size());
  const auto size = static_cast<size_t>(n);
  CallbackData data;
  data.ode = &ode;
  data.n = size;

  // Declaration order is release order reversed: ERKStep memory first, the context last.
  sundials::Context context;
  sundials::Vector y;
  sundials::Vector yp;
  ErkStepMemory erk;

  const auto finish = [&](TerminationReason reason, const std::string& what) {
    if (erk) CollectStatistics(erk.Get(), summary);
    const std::string details = solver_support::IsFailure(reason) ? data.diagnostics.Text() : std::string();
    solver_support::FinishSummary(summary, reason, what, details, limits.ElapsedSeconds());
    return summary;
  };

  try {
    using sundials::Check;
    using sundials::CheckCreated;
    context = sundials::MakeContext();
    y = sundials::MakeSerialVector(y0, context);
    yp = sundials::MakeSerialVector(n, context);

    erk = CheckCreated(ErkStepMemory(ERKStepCreate(ode_callbacks::RhsCallback, t0, y.Get(), context.Get())),
                       "ERKStepCreate");
    Check(ERKStepSetErrHandlerFn(erk.Get(), sundials::ErrorHandlerCallback<ARK_WARNING>, &data.diagnostics),
          "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(erk.Get(), &data), "ERKStepSetUserData");
    Check(ERKStepSetTableNum(erk.Get(), ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");

    const sundials::Vector atol = sundials::MakeToleranceVector(system, options_, 1.0, context);
    Check(ERKStepSVtolerances(erk.Get(), options_.rtol, atol.Get()), "ERKStepSVtolerances");  // ARKODE keeps a copy

    if (options_.initial_step_s > 0.0) Check(ERKStepSetInitStep(erk.Get(), options_.initial_step_s), "ERKStepSetInitStep");
    if (options_.max_step_s > 0.0) Check(ERKStepSetMaxStep(erk.Get(), options_.max_step_s), "ERKStepSetMaxStep");
    // One step per ERKStepEvolve call (below), so ARKODE's per-call limit never binds; max_steps is ours.
    Check(ERKStepSetMaxNumSteps(erk.Get(), 1000), "ERKStepSetMaxNumSteps");
  } catch (const sundials::SundialsError& e) {
    return finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
  }

  if (ode.Rhs(t0, ConstView(y.Get(), size), View(yp.Get(), size)) != EvalStatus::kOk)
    return finish(TerminationReason::kResidualFailure, "the right-hand side failed at t0 = " + FormatDouble(t0) + " s");
  if (!observer(t0, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
    return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0));

  for (const double t_out : output_times) {
    if (const int flag = ERKStepSetStopTime(erk.Get(), t_out); flag != ARK_SUCCESS)
      return finish(TerminationReason::kSetupFailure, "ERKStepSetStopTime returned " + FlagName(flag));
    for (;;) {
      // One internal step per call: the step budget, wall clock and interrupt are checked every step.
      if (const auto stop = limits.Exceeded())
        return finish(*stop, solver_support::LimitMessage(*stop, options_, summary.t_reached_s));
      long steps = 0;
      ERKStepGetNumSteps(erk.Get(), &steps);
      if (steps >= options_.max_steps)
        return finish(TerminationReason::kTooMuchWork, solver_support::StepBudgetMessage(options_, summary.t_reached_s));
      sunrealtype t_returned = summary.t_reached_s;
      const int flag = ERKStepEvolve(erk.Get(), t_out, y.Get(), &t_returned, ARK_ONE_STEP);
      if (flag < 0)
        return finish(ReasonFor(flag),
                      "ERKStepEvolve returned " + FlagName(flag) + " at t = " + FormatDouble(t_returned) + " s");
      summary.t_reached_s = t_returned;
      if (flag == ARK_TSTOP_RETURN || t_returned >= t_out) break;
    }
    summary.t_reached_s = t_out;
    if (const int flag = ERKStepGetDky(erk.Get(), t_out, 1, yp.Get()); flag != ARK_SUCCESS)
      return finish(TerminationReason::kSetupFailure, "ERKStepGetDky returned " + FlagName(flag));
    if (!observer(t_out, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
      return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_out));
  }
  return finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary.t_reached_s));
}

}  // namespace shotdyn
