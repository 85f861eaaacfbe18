#pragma once
// A SUNLinearSolver that forwards every operation to another one and times its setup
// (factorisation) and solve calls, so a run can report where its time goes.
// Private to solvers/. The wrapped solver stays owned by the caller and must outlive this one.

#include <sundials/sundials_linearsolver.h>

#include <chrono>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::timed_linear_solver {

struct Timings {
  SUNLinearSolver inner = nullptr;
  double setup_s = 0.0;  // factorisations
  double solve_s = 0.0;  // forward / back substitutions
};

namespace detail {
inline Timings& Of(SUNLinearSolver s) { return *static_cast<Timings*>(s->content); }
inline double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
inline SUNLinearSolver_Type GetType(SUNLinearSolver s) { return SUNLinSolGetType(Of(s).inner); }
inline SUNLinearSolver_ID GetId(SUNLinearSolver s) { return SUNLinSolGetID(Of(s).inner); }
inline int Initialize(SUNLinearSolver s) { return SUNLinSolInitialize(Of(s).inner); }
inline int Setup(SUNLinearSolver s, SUNMatrix a) {
  const auto start = std::chrono::steady_clock::now();
  const int flag = SUNLinSolSetup(Of(s).inner, a);
  Of(s).setup_s += Since(start);
  return flag;
}
inline int Solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, sunrealtype tol) {
  const auto start = std::chrono::steady_clock::now();
  const int flag = SUNLinSolSolve(Of(s).inner, a, x, b, tol);
  Of(s).solve_s += Since(start);
  return flag;
}
inline sunindextype LastFlag(SUNLinearSolver s) { return SUNLinSolLastFlag(Of(s).inner); }
inline int Space(SUNLinearSolver s, long* lenrw, long* leniw) { return SUNLinSolSpace(Of(s).inner, lenrw, leniw); }
inline int Free(SUNLinearSolver s) {
  SUNLinSolFreeEmpty(s);  // the wrapped solver and the Timings belong to the caller
  return 0;
}
}  // namespace detail

/// A direct (matrix-based) linear solver timing `timings.inner`; `timings` must outlive it.
inline sundials::LinearSolver MakeTimed(Timings& timings, SUNContext context) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (s == nullptr) throw sundials::SundialsError("SUNLinSolNewEmpty returned NULL");
  s->content = &timings;
  s->ops->gettype = detail::GetType;
  s->ops->getid = detail::GetId;
  s->ops->initialize = detail::Initialize;
  s->ops->setup = detail::Setup;
  s->ops->solve = detail::Solve;
  s->ops->lastflag = detail::LastFlag;
  s->ops->space = detail::Space;
  s->ops->free = detail::Free;
  return sundials::LinearSolver(s);
}

}  // namespace shotdyn::timed_linear_solver
