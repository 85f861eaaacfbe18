#include "solvers/ida/ida_solver.h"

#include <idas/idas.h>
#include <idas/idas_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <exception>
#include <fstream>
#include <vector>

#include "solvers/common/fast_serial_ops.h"
#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_handles.h"
#include "solvers/common/sundials_support.h"
#include "solvers/ida/ida_sensitivity_run.h"
#include "solvers/common/timed_linear_solver.h"
#include "solvers/ida/cj_shifted_jacobian.h"
#include "solvers/ida/held_jacobian_turn.h"
#include "solvers/ida/ida_error_log.h"
#include "solvers/ida/ida_error_weights.h"
#include "solvers/ida/ida_failure_cause.h"
#include "solvers/ida/reduced_klu.h"
#include "solvers/ida/reduced_klu_linear_solver.h"
#include "solvers/ida/refreshing_newton.h"

namespace shotdyn {
namespace {

using solver_support::FirstNonFinite;
using solver_support::MessageNumber;
using sundials::ConstView;
using sundials::View;

struct IdaMemoryDeleter {
  void operator()(void* memory) const noexcept { IDAFree(&memory); }
};
using IdaMemory = sundials::UniqueHandle<void*, IdaMemoryDeleter>;

// Newton matrices shifted to a new cj (cj_shifted_jacobian.h) before the model is evaluated
// again. Measured on the fired round (160 + 48, rtol 1e-6): 2 or 3 keep IDA's 2651 steps and
// cut 15 evaluations to 6 or 4; at 5 and beyond the steps rose to ≈ 9800 (the held matrix
// had grown too stale for Newton's first correction), so 2 leaves a margin.
constexpr int kMaxCjShifts = 2;

/// Shared with the C callbacks through IDA's user_data pointer (`diagnostics`: eh_data).
struct CallbackData {
  const DaeSystem* system = nullptr;
  const CscPattern* pattern = nullptr;
  size_t n = 0;
  IdaLinearSolverKind kind = IdaLinearSolverKind::kKlu;
  std::vector<double> jacobian_values;  // dense variant: pattern values before scattering
  void* ida = nullptr;                   // IDA's memory, for its step count in the Jacobian callback
  CjShiftedJacobian* shifted = nullptr;  // held Newton matrix shifted to a new cj (may be disabled)
  HeldJacobianTurn* turn = nullptr;      // the turn since the last model Jacobian, for both bounds
  sundials::CallbackDiagnostics diagnostics;  // assigned only when something went wrong
  double residual_s = 0.0;         // time in the residual callback
  double jacobian_s = 0.0;         // time in the Jacobian callback (evaluation and copy into IDA's matrix)
  // The turn bound on IDA's held Newton matrix (refreshing_newton.h): 0 = off.
  double max_turn_rad = 0.0;
  bool force_model_jacobian = false;  // the turn bound fired: evaluate, do not shift
  // Stopping on request (SolverOptions::interrupt, max_wall_time_s): `limits` is polled at
  // every residual evaluation, i.e. several times per internal step and during IDACalcIC.
  // A stop makes the residual fail unrecoverably, so IDA returns at once with the
  // last completed step; `stop` latches the reason and tells that apart from a real residual failure.
  const solver_support::RunLimits* limits = nullptr;
  TerminationReason stop = TerminationReason::kSuccess;
  const ida_sensitivity::Run* sensitivity = nullptr;  // forward sensitivities, when requested
  ErrorWeights* weights = nullptr;  // IDA's error weights, when given as our function
};

/// IDA's weight function: IDAWFtolerances hands it the user data.
int ErrorWeightsCallback(N_Vector y, N_Vector w, void* user_data) noexcept {
  return ErrorWeights::Callback(y, w, static_cast<CallbackData*>(user_data)->weights);
}

int SensitivityResidualCallback(int, sunrealtype t, N_Vector y, N_Vector yp, N_Vector residual, N_Vector* ys,
                                N_Vector* yps, N_Vector* rs, void* user, N_Vector, N_Vector, N_Vector) {
  return static_cast<CallbackData*>(user)->sensitivity->Residual(t, y, yp, residual, ys, yps, rs);
}

/// True once the run's limits say stop; the first reason stays in `data.stop`.
bool LatchStop(CallbackData& data) noexcept {
  if (data.stop == TerminationReason::kSuccess)
    if (const auto reason = data.limits->Exceeded()) data.stop = *reason;
  return data.stop != TerminationReason::kSuccess;
}

std::string FlagName(int flag) { return sundials::FlagName(IDAGetReturnFlagName, flag); }

// The recorders run only on failure paths; they must not let bad_alloc escape into C.
void RecordException(std::string& out, const char* where, double t, const char* what) noexcept {
  try {
    out = std::string(where) + " threw at t = " + MessageNumber(t) + " s: " + what;
  } catch (...) {
  }
}

// `what` names the entry in model terms (DaeSystem::ComponentName), e.g. "row of rod.node[5].vy".
void RecordNonFinite(CallbackData& data, const char* where, double t, const std::string& what) noexcept {
  try {
    data.diagnostics.nonfinite =
        std::string(where) + " produced a non-finite value at t = " + MessageNumber(t) + " s (" + what + ")";
  } catch (...) {
  }
}

/// The Jacobian entry k of `pattern` as "∂F[row name]/∂y[column name]".
std::string JacobianEntryLabel(const DaeSystem& system, const CscPattern& pattern, std::ptrdiff_t k) {
  const auto col_ptrs = pattern.ColumnPointers();
  const auto column = std::upper_bound(col_ptrs.begin(), col_ptrs.end(), k) - col_ptrs.begin() - 1;
  const auto row = pattern.RowIndices()[static_cast<size_t>(k)];
  return "entry " + std::to_string(k) + ": row of " + ComponentLabel(system, row) + ", column " +
         ComponentLabel(system, column);
}

int ResidualCallback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (LatchStop(data)) return -1;
  const solver_support::ScopedTimer timer(data.residual_s);
  try {
    const std::span<double> residual = View(r, data.n);
    const EvalStatus status = data.system->Residual(t, ConstView(y, data.n), ConstView(yp, data.n), residual);
    if (status != EvalStatus::kOk) return sundials::ToSundials(status);
    // A NaN residual would otherwise poison the Newton iteration; let IDA cut the step.
    if (const auto bad = FirstNonFinite(residual); bad >= 0) {
      RecordNonFinite(data, "residual", t, "entry " + std::to_string(bad) + ": row of " + ComponentLabel(*data.system, bad));
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    RecordException(data.diagnostics.callback_error, "residual", t, e.what());
  } catch (...) {
    RecordException(data.diagnostics.callback_error, "residual", t, "unknown exception");
  }
  return -1;
}

/// refreshing_newton::StaleTest: the held Newton matrix has turned by more than the bound
/// since its model evaluation (held_jacobian_turn.h).
bool HeldJacobianTurned(void* user_data, void* ida_mem) {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (data.max_turn_rad <= 0.0) return false;
  sunrealtype t = 0.0;
  if (IDAGetCurrentTime(ida_mem, &t) < 0) return false;
  if (data.turn->TurnAtHeldRate(t) <= data.max_turn_rad) return false;
  data.force_model_jacobian = true;
  return true;
}

// J = ∂F/∂y + cj ∂F/∂y' on the system's fixed CSC pattern.
int JacobianCallback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector /*r*/, SUNMatrix jac,
                     void* user_data, N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  const solver_support::ScopedTimer timer(data.jacobian_s);
  try {
    const CscPattern& pattern = *data.pattern;
    const auto nnz = static_cast<size_t>(pattern.NonZeros());
    std::span<double> values;
    if (data.kind == IdaLinearSolverKind::kKlu) {
      // IDA calls SUNMatZero before this, which for a sparse matrix clears the column
      // pointers and row indices too: restore the whole pattern every time.
      sundials::WritePattern(pattern, jac);
      values = {SUNSparseMatrix_Data(jac), nnz};
    } else {
      values = data.jacobian_values;
    }
    long steps = 0;
    IDAGetNumSteps(data.ida, &steps);
    const bool forced = std::exchange(data.force_model_jacobian, false);
    if (forced || !data.shifted->TryShift(steps, data.turn->TurnAtRateOf(t, ConstView(y, data.n)), cj, values)) {
      const EvalStatus status = data.system->Jacobian(t, ConstView(y, data.n), ConstView(yp, data.n), cj, values);
      if (status != EvalStatus::kOk) return sundials::ToSundials(status);
      if (const auto bad = FirstNonFinite(values); bad >= 0) {
        RecordNonFinite(data, "Jacobian", t, JacobianEntryLabel(*data.system, pattern, bad));
        return 1;
      }
      data.shifted->Hold(steps, cj, values);
      data.turn->Hold(t, ConstView(y, data.n));
    }
    if (data.kind == IdaLinearSolverKind::kDense) {
      // Column-major dense storage, already zeroed by IDA; the pattern has no duplicates.
      sunrealtype** columns = SUNDenseMatrix_Cols(jac);
      const auto col_ptrs = pattern.ColumnPointers();
      const auto rows = pattern.RowIndices();
      for (size_t col = 0; col < data.n; ++col)
        for (auto k = col_ptrs[col]; k < col_ptrs[col + 1]; ++k)
          columns[col][rows[static_cast<size_t>(k)]] = values[static_cast<size_t>(k)];
    }
    return 0;
  } catch (const std::exception& e) {
    RecordException(data.diagnostics.callback_error, "Jacobian", t, e.what());
  } catch (...) {
    RecordException(data.diagnostics.callback_error, "Jacobian", t, "unknown exception");
  }
  return -1;
}

TerminationReason ReasonFor(int flag) {
  switch (flag) {
    case IDA_TOO_MUCH_WORK: return TerminationReason::kTooMuchWork;
    case IDA_ERR_FAIL: return TerminationReason::kErrorTestFailures;
    case IDA_CONV_FAIL:
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
    case IDA_NLS_SETUP_FAIL:
    case IDA_NLS_FAIL:
    case IDA_CONSTR_FAIL: return TerminationReason::kConvergenceFailures;
    case IDA_RES_FAIL:
    case IDA_REP_RES_ERR:
    case IDA_FIRST_RES_FAIL: return TerminationReason::kResidualFailure;
    default:
      // IDA_TOO_MUCH_ACC (tolerances below what double precision can deliver),
      // IDA_ILL_INPUT, IDA_MEM_FAIL, ...: the run was set up wrongly.
      return TerminationReason::kSetupFailure;
  }
}

void CollectStatistics(void* ida, SolverSummary& summary) {
  long residual = 0;
  long linear_residual = 0;  // finite-difference Jacobian residuals: 0 with the exact Jacobian
  int order = 0;
  IDAGetNumSteps(ida, &summary.steps);
  IDAGetNumResEvals(ida, &residual);
  IDAGetNumLinResEvals(ida, &linear_residual);
  summary.residual_evaluations = residual + linear_residual;
  IDAGetNumJacEvals(ida, &summary.jacobian_evaluations);
  IDAGetNumLinSolvSetups(ida, &summary.linear_setups);
  IDAGetNumNonlinSolvIters(ida, &summary.newton_iterations);
  IDAGetNumErrTestFails(ida, &summary.error_test_failures);
  IDAGetNumNonlinSolvConvFails(ida, &summary.convergence_failures);
  IDAGetLastOrder(ida, &order);
  summary.order_last = order;
  IDAGetLastStep(ida, &summary.step_last_s);
}

}  // namespace

IdaSolver::IdaSolver(IdaLinearSolverKind kind, const SolverOptions& options)
    : kind_(kind), options_(options), name_(kind == IdaLinearSolverKind::kKlu ? "ida-klu" : "ida-dense") {
  solver_support::ValidateCommonOptions(options);
}

SolverSummary IdaSolver::Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                               std::span<const double> yp0, std::span<const double> output_times,
                               const OutputObserver& observer) {
  const solver_support::RunLimits limits(options_);  // the wall-clock budget runs from here
  solver_support::ValidateProblem(system, t0, y0, yp0, output_times);
  if (sensitivity_.system != nullptr && &sensitivity_.system->System() != &system)
    throw std::invalid_argument("IdaSolver: the sensitivity request is for another system than the one solved");

  SolverSummary summary;
  summary.solver = name_;
  summary.t_reached_s = t0;

  const CscPattern& pattern = system.JacobianPattern();
  const auto n = static_cast<sunindextype>(system.Size());
  const auto size = static_cast<size_t>(n);

  CallbackData data;
  std::optional<ErrorWeights> weights;  // outlives the IDA memory (declared before it)
  data.system = &system;
  data.pattern = &pattern;
  data.n = size;
  data.kind = kind_;
  data.limits = &limits;
  if (kind_ == IdaLinearSolverKind::kDense) data.jacobian_values.assign(static_cast<size_t>(pattern.NonZeros()), 0.0);

  // Declaration order is release order reversed: IDA memory first, the context last.
  sundials::Context context;
  sundials::Vector y;
  sundials::Vector yp;
  sundials::Matrix matrix;
  std::unique_ptr<ReducedKlu> reduced;  // klu-reduced: the Schur complement and KLU on it
  sundials::LinearSolver linear_solver;
  timed_linear_solver::Timings linear_timings;  // factorisation and solve times of linear_solver
  sundials::LinearSolver timed_solver;  // wraps linear_solver; released before it
  refreshing_newton::NonlinearSolver newton;  // with a turn bound only; released after IDA
  IdaMemory ida;
  std::unique_ptr<ida_sensitivity::Run> sensitivity;  // released before the IDAS memory
  const std::unique_ptr<ErrorLog> error_log = ErrorLog::FromEnvironment(system);
  // Without multipliers only: on the driven whirl rod (a spin drive's multiplier) shifts
  // doubled Newton's convergence failures (69 → 138 at 200 elements, rtol 1e-5) for no gain.
  CjShiftedJacobian shifted(system, pattern, system.HasAlgebraic() ? 0 : kMaxCjShifts);
  data.shifted = &shifted;
  HeldJacobianTurn turn(system);
  data.turn = &turn;

  const auto finish = [&](TerminationReason reason, const std::string& what) {
    if (ida) CollectStatistics(ida.Get(), summary);
    summary.jacobian_evaluations -= shifted.Shifts();  // IDA counts requests; these are model evaluations
    // Diagnostics of recovered trouble (a cut step after a NaN) would only confuse a success,
    // and a requested stop is not trouble (IDA reports it as a failed residual).
    const bool failed = solver_support::IsFailure(reason) && reason != TerminationReason::kWallClockLimit &&
                        reason != TerminationReason::kInterrupted;
    solver_support::FinishSummary(summary, reason, what, failed ? data.diagnostics.Text() : std::string(),
                                  limits.ElapsedSeconds());
    summary.residual_time_s = data.residual_s;
    summary.jacobian_time_s = data.jacobian_s;
    summary.factorisation_time_s = linear_timings.setup_s;
    summary.linear_solve_time_s = linear_timings.solve_s;
    return summary;
  };

  try {
    using sundials::Check;
    using sundials::CheckCreated;
    context = sundials::MakeContext();
    y = sundials::MakeSerialVector(y0, context);
    yp = sundials::MakeSerialVector(yp0, context);
    // Before IDAInit: IDA clones its history and work vectors from y (fast_serial_ops.h).
    sundials::UseFastSerialOps(y.Get());

    ida = CheckCreated(IdaMemory(IDACreate(context.Get())), "IDACreate");
    Check(IDASetErrHandlerFn(ida.Get(), sundials::ErrorHandlerCallback<IDA_WARNING>, &data.diagnostics),
          "IDASetErrHandlerFn");
    Check(IDAInit(ida.Get(), ResidualCallback, t0, y.Get(), yp.Get()), "IDAInit");
    Check(IDASetUserData(ida.Get(), &data), "IDASetUserData");
    data.ida = ida.Get();

    const sundials::Vector atol = sundials::MakeToleranceVector(system, options_, options_.atol_multiplier, context);
    Check(IDASVtolerances(ida.Get(), options_.rtol, atol.Get()), "IDASVtolerances");  // IDA keeps a copy
    if (sensitivity_.system == nullptr) {
      // The same weights in one pass (ida_error_weights.h); IDASVtolerances above still checks
      // rtol and atol as before. With sensitivities IDAS keeps its own: its estimated
      // sensitivity weights (IDASensEEtolerances) call the state's weight function on p̄-scaled
      // s_i, and the 6.4 guide does not say that a user's one is supported there.
      weights.emplace(options_.rtol, ConstView(atol.Get(), size));
      data.weights = &*weights;
      Check(IDAWFtolerances(ida.Get(), ErrorWeightsCallback), "IDAWFtolerances");
    }

    if (kind_ == IdaLinearSolverKind::kKlu) {
      // KLU's symbolic analysis runs on the first setup and is reused by every later
      // refactorisation: this pattern must hold for the whole run.
      matrix = sundials::MakeSparseMatrix(pattern, context);
      if (options_.newton_linear_solver == NewtonLinearSolver::kKluReduced) {
        // The kinematic unknowns (rows p' − v, q' − ½ q ⊗ ω) are eliminated (kinematic_schur.h).
        std::vector<bool> candidate(size);
        for (size_t i = 0; i < size; ++i)
          candidate[i] = system.Kinds()[i] == ComponentKind::kPosition || system.Kinds()[i] == ComponentKind::kOrientation;
        reduced = std::make_unique<ReducedKlu>(pattern, candidate, options_.klu_ordering);
        if (reduced->Schur().EliminatedCount() == 0) reduced.reset();  // nothing to gain: plain KLU
      }
      linear_solver = reduced ? reduced_klu_linear_solver::Make(*reduced, context.Get())
                              : sundials::MakeKluSolver(y.Get(), matrix, options_.klu_ordering, context);
    } else {
      matrix = CheckCreated(sundials::Matrix(SUNDenseMatrix(n, n, context.Get())), "SUNDenseMatrix");
      linear_solver = CheckCreated(sundials::LinearSolver(SUNLinSol_Dense(y.Get(), matrix.Get(), context.Get())),
                                   "SUNLinSol_Dense");
    }
    linear_timings.inner = linear_solver.Get();
    timed_solver = timed_linear_solver::MakeTimed(linear_timings, context.Get());
    Check(IDASetLinearSolver(ida.Get(), timed_solver.Get(), matrix.Get()), "IDASetLinearSolver");
    Check(IDASetJacFn(ida.Get(), JacobianCallback), "IDASetJacFn");

    Check(IDASetMaxOrd(ida.Get(), options_.max_order), "IDASetMaxOrd");
    Check(IDASetNonlinConvCoef(ida.Get(), options_.newton_tolerance), "IDASetNonlinConvCoef");
    data.max_turn_rad = options_.jacobian_max_turn_rad;
    if (data.max_turn_rad > 0.0 || options_.newton_min_iterations > 1) {
      // Our Newton (SUNDIALS' own, forwarding) in place of the one IDAInit made, to add the turn
      // bound and the least number of iterations a step.
      newton = refreshing_newton::Make(y.Get(), HeldJacobianTurned, &data, options_.newton_min_iterations,
                                       context.Get());
      Check(IDASetNonlinearSolver(ida.Get(), newton.Get()), "IDASetNonlinearSolver");
    }

    Check(IDASetDeltaCjLSetup(ida.Get(), options_.ida_delta_cj_lsetup), "IDASetDeltaCjLSetup");
    if (options_.initial_step_s > 0.0) Check(IDASetInitStep(ida.Get(), options_.initial_step_s), "IDASetInitStep");
    if (options_.max_step_s > 0.0) Check(IDASetMaxStep(ida.Get(), options_.max_step_s), "IDASetMaxStep");
    // Never step past the last output: models need not be defined beyond it.
    Check(IDASetStopTime(ida.Get(), output_times.back()), "IDASetStopTime");

    if (system.HasAlgebraic()) {
      const sundials::Vector id = sundials::MakeSerialVector(n, context);
      const std::span<double> id_values = View(id.Get(), size);
      for (size_t i = 0; i < size; ++i) id_values[i] = system.IsAlgebraic(static_cast<int>(i)) ? 0.0 : 1.0;
      Check(IDASetId(ida.Get(), id.Get()), "IDASetId");  // IDA keeps a copy
      // Constraints are in stabilised index-2 (GGL) form: keep the multipliers out of the error test.
      Check(IDASetSuppressAlg(ida.Get(), SUNTRUE), "IDASetSuppressAlg");
    }
    if (sensitivity_.system != nullptr) {
      sensitivity = std::make_unique<ida_sensitivity::Run>(ida.Get(), context.Get(), sensitivity_, t0, y.Get(),
                                                           SensitivityResidualCallback, options_.rtol, atol.Get());
      data.sensitivity = sensitivity.get();
    }
  } catch (const sundials::SundialsError& e) {
    return finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
  }

  if (system.HasAlgebraic() && options_.compute_initial_conditions) {
    // Algebraic y and differential y' from the differential y, so that F(t0, y0, y'0) = 0.
    const int flag = IDACalcIC(ida.Get(), IDA_YA_YDP_INIT, output_times.front());
    if (flag < 0 && data.stop != TerminationReason::kSuccess) return finish(data.stop, solver_support::LimitMessage(data.stop, options_, t0));
    if (flag < 0) {
      std::string what = "IDACalcIC returned " + FlagName(flag) + " at t = " + MessageNumber(t0) + " s";
      if (const std::string cause = LikelyCause(flag, ida.Get(), system, context); !cause.empty())
        what += "; likely cause: " + cause;
      return finish(TerminationReason::kSetupFailure, what);
    }
    if (const int get = IDAGetConsistentIC(ida.Get(), y.Get(), yp.Get()); get < 0)
      return finish(TerminationReason::kSetupFailure, "IDAGetConsistentIC returned " + FlagName(get));
  }

  if (sensitivity) sensitivity->Observe(ida.Get(), t0, true);
  if (!observer(t0, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
    return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t0));

  for (const double t_out : output_times) {
    // Also between outputs: IDA may reach t_out by interpolation, with no residual call.
    if (LatchStop(data)) return finish(data.stop, solver_support::LimitMessage(data.stop, options_, summary.t_reached_s));
    // max_steps is a budget for the whole run, IDA's limit is per IDASolve call.
    long steps_taken = 0;
    IDAGetNumSteps(ida.Get(), &steps_taken);
    const long remaining = options_.max_steps - steps_taken;
    if (remaining <= 0)  // IDASetMaxNumSteps(0) would restore IDA's default of 500
      return finish(TerminationReason::kTooMuchWork, solver_support::StepBudgetMessage(options_, summary.t_reached_s));
    IDASetMaxNumSteps(ida.Get(), remaining);

    sunrealtype t_returned = summary.t_reached_s;
    const int flag = error_log ? SolveLogged(ida.Get(), t_out, t_returned, y.Get(), yp.Get(), remaining, *error_log, context)
                               : IDASolve(ida.Get(), t_out, &t_returned, y.Get(), yp.Get(), IDA_NORMAL);
    summary.t_reached_s = t_returned;
    if (flag < 0 && data.stop != TerminationReason::kSuccess) return finish(data.stop, solver_support::LimitMessage(data.stop, options_, t_returned));
    if (flag < 0) {
      std::string what = "IDASolve returned " + FlagName(flag) + " at t = " + MessageNumber(t_returned) + " s";
      if (flag == IDA_TOO_MUCH_WORK) what += " after using the budget of " + std::to_string(options_.max_steps) + " steps";
      if (const std::string cause = LikelyCause(flag, ida.Get(), system, context); !cause.empty())
        what += "; likely cause: " + cause;
      return finish(ReasonFor(flag), what);
    }
    if (sensitivity && sensitivity->Observe(ida.Get(), t_returned, false) < 0)
      return finish(TerminationReason::kSetupFailure, "IDAGetSens failed at t = " + MessageNumber(t_returned) + " s");
    if (!observer(t_returned, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
      return finish(TerminationReason::kStoppedByObserver, solver_support::ObserverStopMessage(t_returned));
  }
  return finish(TerminationReason::kSuccess, solver_support::ReachedMessage(summary.t_reached_s));
}

}  // namespace shotdyn
