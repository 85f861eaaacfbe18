#include "solvers/cvode/cvode_solver.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>

#include <string>

#include "solvers/common/ode_callbacks.h"
#include "solvers/common/ode_form_run.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {
namespace {

struct CvodeMemoryDeleter {
  void operator()(void* memory) const noexcept { CVodeFree(&memory); }
};
using CvodeMemory = sundials::UniqueHandle<void*, CvodeMemoryDeleter>;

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

const ode_form_run::OneStepCalls kCvodeCalls{
    .set_stop_time = CVodeSetStopTime,
    .set_stop_time_name = "CVodeSetStopTime",
    .get_num_steps = CVodeGetNumSteps,
    .step = CVode,
    .step_name = "CVode",
    .one_step = CV_ONE_STEP,
    .tstop_return = CV_TSTOP_RETURN,
    .get_dky = CVodeGetDky,
    .get_dky_name = "CVodeGetDky",
    .get_return_flag_name = CVodeGetReturnFlagName,
    .reason_for = ReasonFor,
    .collect_statistics = CollectStatistics,
};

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
  ode_form_run::OdeFormRun run(kCvodeCalls, Name(), options_, system, t0, y0, output_times);  // throws if refused

  // Declared after the run (its vectors and context): released first, CVODE memory first.
  sundials::Matrix matrix;
  sundials::LinearSolver linear_solver;
  CvodeMemory cvode;

  try {
    using sundials::Check;
    using sundials::CheckCreated;
    run.CreateVectors();
    cvode = CheckCreated(CvodeMemory(CVodeCreate(CV_BDF, run.Context().Get())), "CVodeCreate");
    Check(CVodeSetErrHandlerFn(cvode.Get(), sundials::ErrorHandlerCallback<CV_WARNING>, run.Diagnostics()),
          "CVodeSetErrHandlerFn");
    Check(CVodeInit(cvode.Get(), ode_callbacks::RhsCallback, t0, run.Y()), "CVodeInit");
    Check(CVodeSetUserData(cvode.Get(), run.CallbackData()), "CVodeSetUserData");

    const sundials::Vector atol = run.MakeToleranceVector();
    Check(CVodeSVtolerances(cvode.Get(), options_.rtol, atol.Get()), "CVodeSVtolerances");  // CVODE keeps a copy

    // Newton with the exact Jacobian −D⁻¹ ∂F/∂y on the DAE's pattern, KLU.
    matrix = sundials::MakeSparseMatrix(system.JacobianPattern(), run.Context());
    linear_solver = sundials::MakeKluSolver(run.Y(), matrix, options_.klu_ordering, run.Context());
    Check(CVodeSetLinearSolver(cvode.Get(), linear_solver.Get(), matrix.Get()), "CVodeSetLinearSolver");
    Check(CVodeSetJacFn(cvode.Get(), ode_callbacks::JacobianCallback), "CVodeSetJacFn");

    Check(CVodeSetMaxOrd(cvode.Get(), options_.max_order), "CVodeSetMaxOrd");
    if (options_.initial_step_s > 0.0) Check(CVodeSetInitStep(cvode.Get(), options_.initial_step_s), "CVodeSetInitStep");
    if (options_.max_step_s > 0.0) Check(CVodeSetMaxStep(cvode.Get(), options_.max_step_s), "CVodeSetMaxStep");
    // One step per CVode call (OdeFormRun::Integrate), so CVODE's per-call limit never binds;
    // max_steps is ours.
    Check(CVodeSetMaxNumSteps(cvode.Get(), 1000), "CVodeSetMaxNumSteps");
  } catch (const sundials::SundialsError& e) {
    return run.Finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what(), cvode.Get());
  }
  return run.Integrate(cvode.Get(), observer);
}

}  // namespace shotdyn
