#pragma once
// A SUNLinearSolver that forwards every operation to another one and times its setup
// (factorisation) and solve calls, so a run can report where its time goes.
// Private to solvers/. The wrapped solver stays owned by the caller and must outlive this one.

#include <sundials/sundials_linearsolver.h>

#include <chrono>

#include "solvers/common/custom_linear_solver.h"

namespace shotdyn::timed_linear_solver {

struct Timings {
  SUNLinearSolver inner = nullptr;
  double setup_s = 0.0;  // factorisations
  double solve_s = 0.0;  // forward / back substitutions
};

struct Ops {
  static Timings& Of(SUNLinearSolver s) { return *static_cast<Timings*>(s->content); }
  static double Since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  static SUNLinearSolver_Type GetType(SUNLinearSolver s) { return SUNLinSolGetType(Of(s).inner); }
  static SUNLinearSolver_ID GetId(SUNLinearSolver s) { return SUNLinSolGetID(Of(s).inner); }
  static int Initialize(SUNLinearSolver s) { return SUNLinSolInitialize(Of(s).inner); }
  static int Setup(SUNLinearSolver s, SUNMatrix a) {
    const auto start = std::chrono::steady_clock::now();
    const int flag = SUNLinSolSetup(Of(s).inner, a);
    Of(s).setup_s += Since(start);
    return flag;
  }
  static int Solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, sunrealtype tol) {
    const auto start = std::chrono::steady_clock::now();
    const int flag = SUNLinSolSolve(Of(s).inner, a, x, b, tol);
    Of(s).solve_s += Since(start);
    return flag;
  }
  static sunindextype LastFlag(SUNLinearSolver s) { return SUNLinSolLastFlag(Of(s).inner); }
  static int Space(SUNLinearSolver s, long* lenrw, long* leniw) { return SUNLinSolSpace(Of(s).inner, lenrw, leniw); }
  static int Free(SUNLinearSolver s) {
    SUNLinSolFreeEmpty(s);  // the wrapped solver and the Timings belong to the caller
    return 0;
  }
};

/// A direct (matrix-based) linear solver timing `timings.inner`; `timings` must outlive it.
inline sundials::LinearSolver MakeTimed(Timings& timings, SUNContext context) {
  return sundials::MakeCustomLinearSolver<Ops>(&timings, context);
}

}  // namespace shotdyn::timed_linear_solver
