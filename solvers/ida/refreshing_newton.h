#pragma once
// SUNDIALS' Newton solver for IDA with two changes (issue 17). Private to solvers/ida.
// 1. A caller's test may demand a fresh Newton matrix before a step's iteration starts.
// 2. A least number of iterations per step before IDA's convergence test may accept.
//
// 1.
// IDA 6.4 rebuilds its Newton matrix only when cj = α/h has moved by 25 % or after a Newton
// failure. On a spinning body whose matrix is assembled in gun axes, a matrix held over many
// steps of nearly constant h is turned against the current one by Ω (t − t_J), and Newton then
// fails and retries with a fresh one (the driven whirl rod: ≈ 70 failures in 0.2 s,
// docs/solvers.md). This solver forwards every operation to SUNNonlinSol_Newton and passes
// `callLSetup = true` when `stale(data, ida_mem)` says so. IDA's linear set-up then runs
// as on its own decision (it resets cjold, cjratio and its rate estimate in idaNlsLSetup).
//
// 2. IDA 6.4's test (idaNlsConvTest) accepts the first iterate of a step when ss·‖δ₀‖ ≤ tol,
// with ss = rate/(1 − rate) the contraction rate last measured, on an earlier step whose
// matrix was then fresh. With a held matrix the true rate on this step can be far worse, and
// the first iterate is accepted with part of the predictor's error left in it, the same sign
// step after step. On the driven whirl rod at 0.5 ms steps that error is 5× BDF2's own
// (docs/solvers.md). With `min_iterations` = 2 the test's "converged" on the first iterate is
// overruled, so the rate is measured on every step. A first correction below 1e-4 of the
// tolerance is still accepted: even at the slowest rate IDA accepts (0.9, ss = 9) its error
// is below the tolerance, and a second correction would be rounding with a meaningless rate.

#include <sundials/sundials_nonlinearsolver.h>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::refreshing_newton {

/// True when the Newton matrix IDA holds must be rebuilt before this step's iteration.
using StaleTest = bool (*)(void* data, void* ida_mem);

struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver solver) const noexcept { SUNNonlinSolFree(solver); }
};
using NonlinearSolver = sundials::UniqueHandle<SUNNonlinearSolver, NonlinearSolverDeleter>;

/// Newton on vectors like `y`, rebuilding the matrix whenever IDA asks or `stale` says so,
/// and iterating at least `min_iterations` times a step (1 = IDA's own test; ≤ IDA's 4, its
/// most per attempt). `data` must outlive the solver, and the solver must outlive the IDA
/// memory it is given to.
NonlinearSolver Make(N_Vector y, StaleTest stale, void* data, int min_iterations, SUNContext context);

}  // namespace shotdyn::refreshing_newton
