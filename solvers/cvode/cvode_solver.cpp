#include "solvers/cvode/cvode_solver.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

struct CvodeMemoryDeleter {
  void operator()(void* memory) const noexcept { CVodeFree(&memory); }
};
using CvodeMemory = sundials::UniqueHandle<void*, CvodeMemoryDeleter>;

std::string FlagName(int flag) { return sundials::FlagName(CVodeGetReturnFlagName, flag); }

TerminationReason ReasonFor(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return TerminationReason::kTooMuchWork;
    case CV_ERR_FAILURE: return TerminationReason::kErrorTestFailures;
    case CV_CONV_FAILURE:
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
    case CV_NLS_SETUP_FAIL:
    case CV_NLS_FAIL: return TerminationReason::kConvergenceFailures;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR: return TerminationReason::kResidualFailure;
    default: return TerminationReason::kSetupFailure;  // CV_TOO_MUCH_ACC, CV_ILL_INPUT, CV_MEM_FAIL, ...
  }
}

void CollectStatistics(void* cvode, SolverSummary& summary) {
  int order = 0;
  CVodeGetNumSteps(cvode, &summary.steps);
  CVodeGetNumRhsEvals(cvode, &summary.residual_evaluations);
  CVodeGetNumJacEvals(cvode, &summary.jacobian_evaluations);
  CVodeGetNumLinSolvSetups(cvode, &summary.linear_setups);
  CVodeGetNumNonlinSolvIters(cvode, &summary.newton_iterations);
  CVodeGetNumErrTestFails(cvode, &summary.error_test_failures);
  CVodeGetNumNonlinSolvConvFails(cvode, &summary.convergence_failures);
  CVodeGetLastOrder(cvode, &order);
  summary.order_last = order;
  CVodeGetLastStep(cvode, &summary.step_last_s);
}

}  // namespace

const std::string& CvodeSolver::Name() {
  static const std::string name = "cvode-klu";
  return name;
}

CvodeSolver::CvodeSolver(const SolverOptions& options) : options_(options) {
  solver_support::ValidateCommonOptions(options);
}

std::string CvodeSolver::Refusal(const DaeSystem& system) const {
  return solver_support::OdeFormRefusal(system, Name());
}

SolverSummary CvodeSolver::Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                                 std::span<const double> /*yp0*/, std::span<const double> output_times,
                                 const OutputObserver& observer) {
  const solver_support::RunLimits limits(options_);
  solver_support::ValidateProblem(system, t0, y0, y0, output_times);
  const solver_support::OdeForm ode(system, Name());  // throws if refused

  SolverSummary summary;
  summary.solver = Name();
  summary.t_reached_s = t0;

  const CscPattern& pattern = system.JacobianPattern();
  const auto n = static_cast<sunindextype>(system.Size());
  const auto size = static_cast<size_t>(n);
  CallbackData data;
  data.ode = &ode;
  data.n = size;

  // Declaration order is release order reversed: CVODE memory first, the context last.
  sundials::Context context;
  sundials::Vector y;
  sundials::Vector yp;
  sundials::Matrix matrix;
  sundials::LinearSolver linear_solver;
  CvodeMemory cvode;

  const auto finish = [&](TerminationReason reason, const std::string& what) {
    if (cvode) CollectStatistics(cvode.Get(), summary);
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

    cvode = CheckCreated(CvodeMemory(CVodeCreate(CV_BDF, context.Get())), "CVodeCreate");
    Check(CVodeSetErrHandlerFn(cvode.Get(), sundials::ErrorHandlerCallback<CV_WARNING>, &data.diagnostics),
          "CVodeSetErrHandlerFn");
    Check(CVodeInit(cvode.Get(), ode_callbacks::RhsCallback, t0, y.Get()), "CVodeInit");
    Check(CVodeSetUserData(cvode.Get(), &data), "CVodeSetUserData");

    const sundials::Vector atol = sundials::MakeToleranceVector(system, options_, 1.0, context);
    Check(CVodeSVtolerances(cvode.Get(), options_.rtol, atol.Get()), "CVodeSVtolerances");  // CVODE keeps a copy

    matrix = sundials::MakeSparseMatrix(pattern, context);
    linear_solver = sundials::MakeKluSolver(y.Get(), matrix, options_.klu_ordering, context);
    Check(CVodeSetLinearSolver(cvode.Get(), linear_solver.Get(), matrix.Get()), "CVodeSetLinearSolver");
    Check(CVodeSetJacFn(cvode.Get(), ode_callbacks::JacobianCallback), "CVodeSetJacFn");

    Check(CVodeSetMaxOrd(cvode.Get(), options_.max_order), "CVodeSetMaxOrd");
    if (options_.initial_step_s > 0.0) Check(CVodeSetInitStep(cvode.Get(), options_.initial_step_s), "CVodeSetInitStep");
    if (options_.max_step_s > 0.0) Check(CVodeSetMaxStep(cvode.Get(), options_.max_step_s), "CVodeSetMaxStep");
    // One step per CVode call (below), so CVODE's per-call limit never binds; max_steps is ours.
    Check(CVodeSetMaxNumSteps(cvode.Get(), 1000), "CVodeSetMaxNumSteps");
  } catch (const sundials::SundialsError& e) {
    return finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
  }

  // The observer sees the consistent y' of the ODE form, f(t0, y0).
  if (ode.Rhs(t0, ConstView(y.Get(), size), View(yp.Get(), size)) != EvalStatus::kOk)
    return finish(TerminationReason::kResidualFailure, "the right-hand side failed at t0 = " + FormatDouble(t0) + " s");
  if (!observer(t0, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
    return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0));

  for (const double t_out : output_times) {
    // Never step past an output: models need not be defined beyond the last one.
    if (const int flag = CVodeSetStopTime(cvode.Get(), t_out); flag != CV_SUCCESS)
      return finish(TerminationReason::kSetupFailure, "CVodeSetStopTime returned " + FlagName(flag));
    for (;;) {
      // One internal step per call, so the step budget, the wall clock and the interrupt
      // are checked once per step.
      if (const auto stop = limits.Exceeded())
        return finish(*stop, solver_support::LimitMessage(*stop, options_, summary.t_reached_s));
      long steps = 0;
      CVodeGetNumSteps(cvode.Get(), &steps);
      if (steps >= options_.max_steps)
        return finish(TerminationReason::kTooMuchWork, solver_support::StepBudgetMessage(options_, summary.t_reached_s));
      sunrealtype t_returned = summary.t_reached_s;
      const int flag = CVode(cvode.Get(), t_out, y.Get(), &t_returned, CV_ONE_STEP);
      if (flag < 0)
        return finish(ReasonFor(flag), "CVode returned " + FlagName(flag) + " at t = " + FormatDouble(t_returned) + " s");
      summary.t_reached_s = t_returned;
      if (flag == CV_TSTOP_RETURN || t_returned >= t_out) break;
    }
    summary.t_reached_s = t_out;
    if (const int flag = CVodeGetDky(cvode.Get(), t_out, 1, yp.Get()); flag != CV_SUCCESS)
      return finish(TerminationReason::kSetupFailure, "CVodeGetDky returned " + FlagName(flag));
    if (!observer(t_out, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
      return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_out));
  }
  return finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary.t_reached_s));
}

}  // namespace shotdyn
