#pragma once
// SUNDIALS' Newton solver for IDA with one change: a caller's test may demand a fresh Newton
// matrix before a step's iteration starts (issue 17). Private to solvers/ida.
//
// IDA 6.4 rebuilds its Newton matrix only when cj = α/h has moved by 25 % or after a Newton
// failure. On a spinning body whose matrix is assembled in gun axes, a matrix held over many
// steps of nearly constant h is turned against the current one by Ω (t − t_J), and Newton then
// fails and retries with a fresh one (the driven whirl rod: ≈ 70 failures in 0.2 s,
// docs/solvers.md). This solver forwards every operation to SUNNonlinSol_Newton and passes
// `callLSetup = true` when `stale(data, ida_mem)` says so. IDA's linear set-up then runs
// as on its own decision (it resets cjold, cjratio and its rate estimate in idaNlsLSetup).

#include <sundials/sundials_nonlinearsolver.h>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::refreshing_newton {

/// True when the Newton matrix IDA holds must be rebuilt before this step's iteration.
using StaleTest = bool (*)(void* data, void* ida_mem);

struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver solver) const noexcept { SUNNonlinSolFree(solver); }
};
using NonlinearSolver = sundials::UniqueHandle<SUNNonlinearSolver, NonlinearSolverDeleter>;

/// Newton on vectors like `y`, rebuilding the matrix whenever IDA asks or `stale` says so.
/// `data` must outlive the solver, and the solver must outlive the IDA memory it is given to.
NonlinearSolver Make(N_Vector y, StaleTest stale, void* data, SUNContext context);

}  // namespace shotdyn::refreshing_newton
