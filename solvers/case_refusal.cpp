#include "solvers/case_refusal.h"

#include "solvers/solver_factory.h"

namespace shotdyn {

std::string CaseSolverRefusal(const CaseSpec& spec, const DaeSystem& model) {
  const std::string why = CreateSolver(spec.run.solver, spec.solver)->Refusal(model);
  if (why.empty()) return why;
  return spec.source + ": solver '" + spec.run.solver + "' cannot take this case: " + why +
         (why.find("algebraic") != std::string::npos
              ? " (multipliers come from pins with method = \"constraint\" and from spin drives;"
                " pins with method = \"penalty\" add none)"
              : "");
}

}  // namespace shotdyn
