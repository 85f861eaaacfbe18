#pragma once
// The one place a custom SUNLinearSolver is put together: an empty solver from SUNDIALS with
// `content` and the operations of `Ops`, owned by the returned RAII handle. Private to solvers/.
//
// `Ops` is a struct of static functions with SUNDIALS' signatures: GetType, GetId, Initialize,
// Setup, Solve, LastFlag and Free (which must end with SUNLinSolFreeEmpty), and optionally
// Space. Used by the timing wrapper (timed_linear_solver.h) and the reduced KLU solver
// (solvers/ida/reduced_klu_linear_solver.h).

#include <sundials/sundials_linearsolver.h>

#include "solvers/common/sundials_handles.h"

namespace shotdyn::sundials {

template <class Ops>
LinearSolver MakeCustomLinearSolver(void* content, SUNContext context) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (s == nullptr) throw SundialsError("SUNLinSolNewEmpty returned NULL");
  s->content = content;
  s->ops->gettype = Ops::GetType;
  s->ops->getid = Ops::GetId;
  s->ops->initialize = Ops::Initialize;
  s->ops->setup = Ops::Setup;
  s->ops->solve = Ops::Solve;
  s->ops->lastflag = Ops::LastFlag;
  if constexpr (requires { &Ops::Space; }) s->ops->space = Ops::Space;
  s->ops->free = Ops::Free;
  return LinearSolver(s);
}

}  // namespace shotdyn::sundials
