#include "solvers/ida/refreshing_newton.h"

#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <memory>

namespace shotdyn::refreshing_newton {
namespace {

struct Content {
  SUNNonlinearSolver newton = nullptr;  // owned
  StaleTest stale = nullptr;
  void* data = nullptr;
};

Content& Of(SUNNonlinearSolver s) { return *static_cast<Content*>(s->content); }
SUNNonlinearSolver Inner(SUNNonlinearSolver s) { return Of(s).newton; }

SUNNonlinearSolver_Type GetType(SUNNonlinearSolver) { return SUNNONLINEARSOLVER_ROOTFIND; }
int Initialize(SUNNonlinearSolver s) { return SUNNonlinSolInitialize(Inner(s)); }
int Solve(SUNNonlinearSolver s, N_Vector y0, N_Vector ycor, N_Vector w, sunrealtype tol, sunbooleantype call_setup,
          void* mem) {
  const bool refresh = call_setup == SUNTRUE || Of(s).stale(Of(s).data, mem);
  return SUNNonlinSolSolve(Inner(s), y0, ycor, w, tol, refresh ? SUNTRUE : SUNFALSE, mem);
}
int Free(SUNNonlinearSolver s) {
  if (s == nullptr) return 0;
  if (s->content != nullptr) {
    SUNNonlinSolFree(Inner(s));
    delete static_cast<Content*>(s->content);
    s->content = nullptr;
  }
  SUNNonlinSolFreeEmpty(s);
  return 0;
}
int SetSysFn(SUNNonlinearSolver s, SUNNonlinSolSysFn f) { return SUNNonlinSolSetSysFn(Inner(s), f); }
int SetLSetupFn(SUNNonlinearSolver s, SUNNonlinSolLSetupFn f) { return SUNNonlinSolSetLSetupFn(Inner(s), f); }
int SetLSolveFn(SUNNonlinearSolver s, SUNNonlinSolLSolveFn f) { return SUNNonlinSolSetLSolveFn(Inner(s), f); }
int SetConvTestFn(SUNNonlinearSolver s, SUNNonlinSolConvTestFn f, void* d) {
  return SUNNonlinSolSetConvTestFn(Inner(s), f, d);
}
int SetMaxIters(SUNNonlinearSolver s, int n) { return SUNNonlinSolSetMaxIters(Inner(s), n); }
int GetNumIters(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumIters(Inner(s), n); }
int GetCurIter(SUNNonlinearSolver s, int* n) { return SUNNonlinSolGetCurIter(Inner(s), n); }
int GetNumConvFails(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumConvFails(Inner(s), n); }

}  // namespace

NonlinearSolver Make(N_Vector y, StaleTest stale, void* data, SUNContext context) {
  auto content = std::make_unique<Content>(Content{nullptr, stale, data});
  SUNNonlinearSolver s = SUNNonlinSolNewEmpty(context);
  if (s == nullptr) throw sundials::SundialsError("SUNNonlinSolNewEmpty returned NULL");
  NonlinearSolver made(s);  // content still null: Free releases only the empty shell
  content->newton = SUNNonlinSol_Newton(y, context);
  if (content->newton == nullptr) throw sundials::SundialsError("SUNNonlinSol_Newton returned NULL");
  s->ops->gettype = GetType;
  s->ops->initialize = Initialize;
  s->ops->solve = Solve;
  s->ops->free = Free;
  s->ops->setsysfn = SetSysFn;
  s->ops->setlsetupfn = SetLSetupFn;
  s->ops->setlsolvefn = SetLSolveFn;
  s->ops->setctestfn = SetConvTestFn;
  s->ops->setmaxiters = SetMaxIters;
  s->ops->getnumiters = GetNumIters;
  s->ops->getcuriter = GetCurIter;
  s->ops->getnumconvfails = GetNumConvFails;
  s->content = content.release();  // Free deletes it and the Newton solver
  return made;
}

}  // namespace shotdyn::refreshing_newton
