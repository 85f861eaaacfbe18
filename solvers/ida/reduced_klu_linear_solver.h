#pragma once
// ReducedKlu (reduced_klu.h) as a SUNDIALS direct linear solver on IDA's sparse Newton
// matrix, so IDA (and IDAS' sensitivity corrector, which reuses the state's linear solver)
// call it in place of SUNDIALS' KLU. Private to solvers/ida. The ReducedKlu stays owned by
// the caller and must outlive the returned solver.

#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <memory>

#include "solvers/common/custom_linear_solver.h"
#include "solvers/ida/reduced_klu.h"

namespace shotdyn::reduced_klu_linear_solver {

struct Content {
  ReducedKlu* solver = nullptr;
  sunindextype last_flag = 0;
};

struct Ops {
  static Content& Of(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }
  static SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int Initialize(SUNLinearSolver s) { return static_cast<int>(Of(s).last_flag = 0); }
  static int Setup(SUNLinearSolver s, SUNMatrix a) {
    const auto nnz = static_cast<size_t>(SUNSparseMatrix_NNZ(a));
    return static_cast<int>(Of(s).last_flag = Of(s).solver->Setup({SUNSparseMatrix_Data(a), nnz}));
  }
  static int Solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, sunrealtype /*tol: direct*/) {
    const auto n = static_cast<size_t>(SUNSparseMatrix_Columns(a));
    return static_cast<int>(Of(s).last_flag =
                                Of(s).solver->Solve({N_VGetArrayPointer(b), n}, {N_VGetArrayPointer(x), n}));
  }
  static sunindextype LastFlag(SUNLinearSolver s) { return Of(s).last_flag; }
  static int Free(SUNLinearSolver s) {
    delete static_cast<Content*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return 0;
  }
};

/// A direct linear solver calling `solver` (which must outlive it) on IDA's CSC matrix.
inline sundials::LinearSolver Make(ReducedKlu& solver, SUNContext context) {
  auto content = std::make_unique<Content>(Content{&solver, 0});
  sundials::LinearSolver made = sundials::MakeCustomLinearSolver<Ops>(content.get(), context);
  static_cast<void>(content.release());  // Ops::Free deletes it
  return made;
}

}  // namespace shotdyn::reduced_klu_linear_solver
