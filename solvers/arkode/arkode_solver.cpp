#include "solvers/arkode/arkode_solver.h"

#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "solvers/common/ode_callbacks.h"
#include "solvers/common/ode_form_run.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn {
namespace {

struct ErkStepMemoryDeleter {
  void operator()(void* memory) const noexcept { ERKStepFree(&memory); }
};
using ErkStepMemory = sundials::UniqueHandle<void*, ErkStepMemoryDeleter>;

// Dormand–Prince 5(4): the solution is propagated with the 5th-order weights.
constexpr int kMethodOrder = 5;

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

// max_i |x_i w_i|, in place of the serial vector's weighted RMS norm (w = 1/(rtol |y_i| + atol_i)),
// for ERKStep's error test.
//
// Why: SUNDIALS accepts a step when the WRMS norm of the local error estimate is ≤ 1, so one
// component may carry √N times its tolerance (26 on the default round's 702 unknowns) while
// the others are small. An implicit BDF method damps such an error in a stiff component
// within a step or two; an explicit method at its stability bound (|R(hλ)| ≈ 1, where its
// steps sit on a shot model) carries it on. On the default APFSDS round (atol 1e-2 rad/s on
// angular velocities, spin ≈ 0 so atol is the whole tolerance) the spins of the nodes
// rattled with 0.5-1.6 rad/s rms (ida-klu: 0.001-0.01), the driving band's node among them,
// and the band's regularised Coulomb friction, a stiff and odd but nonlinear function of
// that spin, turned the rattle into a net torque: +0.42 rad/s of spin at exit, against
// +0.018 from ida-klu, cvode-klu and genalpha, unchanged with rtol alone (the error lived in
// atol), gone at atol 1e-3 rad/s. With the max norm every component meets its own
// tolerance: +0.0182 rad/s at the case's tolerance, and fewer steps (4829 against 5365, 264
// rejected against 501), the rattle having cost more than it saved.
// tests/models/solver_agreement_test.cpp fails with the WRMS norm.
sunrealtype WeightedMaxNorm(N_Vector x, N_Vector w) {
  const sunindextype n = N_VGetLength(x);
  const sunrealtype* xd = N_VGetArrayPointer(x);
  const sunrealtype* wd = N_VGetArrayPointer(w);
  sunrealtype norm = 0.0;
  for (sunindextype i = 0; i < n; ++i) norm = std::max(norm, std::abs(xd[i] * wd[i]));
  return norm;
}

const ode_form_run::OneStepCalls kErkStepCalls{
    .set_stop_time = ERKStepSetStopTime,
    .set_stop_time_name = "ERKStepSetStopTime",
    .get_num_steps = ERKStepGetNumSteps,
    .step = ERKStepEvolve,
    .step_name = "ERKStepEvolve",
    .one_step = ARK_ONE_STEP,
    .tstop_return = ARK_TSTOP_RETURN,
    .get_dky = ERKStepGetDky,
    .get_dky_name = "ERKStepGetDky",
    .get_return_flag_name = ERKStepGetReturnFlagName,
    .reason_for = ReasonFor,
    .collect_statistics = CollectStatistics,
};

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
  ode_form_run::OdeFormRun run(kErkStepCalls, Name(), options_, system, t0, y0, output_times);  // throws if refused

  // Declared after the run (its vectors and context): released first.
  ErkStepMemory erk;

  try {
    using sundials::Check;
    using sundials::CheckCreated;
    run.CreateVectors();
    // Before ERKStepCreate, which clones y (with its operations) for the error weights and
    // the error estimate.
    run.Y()->ops->nvwrmsnorm = WeightedMaxNorm;
    erk = CheckCreated(ErkStepMemory(ERKStepCreate(ode_callbacks::RhsCallback, t0, run.Y(), run.Context().Get())),
                       "ERKStepCreate");
    Check(ERKStepSetErrHandlerFn(erk.Get(), sundials::ErrorHandlerCallback<ARK_WARNING>, run.Diagnostics()),
          "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(erk.Get(), run.CallbackData()), "ERKStepSetUserData");
    Check(ERKStepSetTableNum(erk.Get(), ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");

    const sundials::Vector atol = run.MakeToleranceVector();
    Check(ERKStepSVtolerances(erk.Get(), options_.rtol, atol.Get()), "ERKStepSVtolerances");  // ARKODE keeps a copy

    if (options_.initial_step_s > 0.0) Check(ERKStepSetInitStep(erk.Get(), options_.initial_step_s), "ERKStepSetInitStep");
    if (options_.max_step_s > 0.0) Check(ERKStepSetMaxStep(erk.Get(), options_.max_step_s), "ERKStepSetMaxStep");
    // One step per ERKStepEvolve call (OdeFormRun::Integrate), so ARKODE's per-call limit
    // never binds; max_steps is ours.
    Check(ERKStepSetMaxNumSteps(erk.Get(), 1000), "ERKStepSetMaxNumSteps");
  } catch (const sundials::SundialsError& e) {
    return run.Finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what(), erk.Get());
  }
  return run.Integrate(erk.Get(), observer);
}

}  // namespace shotdyn
