#include "solvers/ida/refreshing_newton.h"

#include <sundials/sundials_nvector.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <memory>

namespace shotdyn::refreshing_newton {
namespace {

struct Content {
  SUNNonlinearSolver newton = nullptr;  // owned
  StaleTest stale = nullptr;
  void* data = nullptr;
  int min_iterations = 1;
  SUNNonlinSolConvTestFn ida_test = nullptr;  // IDA's own test and its data, wrapped by ConvTest
  void* ida_test_data = nullptr;
};

Content& Of(SUNNonlinearSolver s) { return *static_cast<Content*>(s->content); }
SUNNonlinearSolver Inner(SUNNonlinearSolver s) { return Of(s).newton; }

SUNNonlinearSolver_Type GetType(SUNNonlinearSolver) { return SUNNONLINEARSOLVER_ROOTFIND; }
int Initialize(SUNNonlinearSolver s) { return SUNNonlinSolInitialize(Inner(s)); }
int Solve(SUNNonlinearSolver s, N_Vector y0, N_Vector ycor, N_Vector w, sunrealtype tol, sunbooleantype call_setup,
          void* mem) {
  const bool refresh = call_setup == SUNTRUE || (Of(s).stale != nullptr && Of(s).stale(Of(s).data, mem));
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
/// IDA's test, overruled while fewer than min_iterations corrections have been made, unless the
/// correction is already below 1e-4 of the tolerance (converged at any rate IDA accepts).
int ConvTest(SUNNonlinearSolver inner, N_Vector ycor, N_Vector del, sunrealtype tol, N_Vector ewt, void* c) {
  const Content& content = *static_cast<const Content*>(c);
  const int result = content.ida_test(inner, ycor, del, tol, ewt, content.ida_test_data);
  if (result != SUN_NLS_SUCCESS || content.min_iterations <= 1) return result;
  int m = 0;  // this correction's index, 0 for the first
  if (SUNNonlinSolGetCurIter(inner, &m) != SUN_NLS_SUCCESS) return result;
  if (m + 1 >= content.min_iterations) return result;
  // ss ≤ 0.9 / (1 − 0.9) = 9 for any rate IDA accepts (RATEMAX), so ss·‖δ‖ ≤ 9e-4 tol.
  constexpr double kNothingLeft = 1e-4;
  if (N_VWrmsNorm(del, ewt) <= kNothingLeft * tol) return result;
  return SUN_NLS_CONTINUE;
}
int SetConvTestFn(SUNNonlinearSolver s, SUNNonlinSolConvTestFn f, void* d) {
  Of(s).ida_test = f;
  Of(s).ida_test_data = d;
  return SUNNonlinSolSetConvTestFn(Inner(s), ConvTest, &Of(s));
}
int SetMaxIters(SUNNonlinearSolver s, int n) { return SUNNonlinSolSetMaxIters(Inner(s), n); }
int GetNumIters(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumIters(Inner(s), n); }
int GetCurIter(SUNNonlinearSolver s, int* n) { return SUNNonlinSolGetCurIter(Inner(s), n); }
int GetNumConvFails(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumConvFails(Inner(s), n); }

}  // namespace

NonlinearSolver Make(N_Vector y, StaleTest stale, void* data, int min_iterations, SUNContext context) {
  auto content = std::make_unique<Content>(Content{nullptr, stale, data, min_iterations, nullptr, nullptr});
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
