#include "solvers/solver_factory.h"

#include <stdexcept>

#include "solvers/arkode/arkode_solver.h"
#include "solvers/cvode/cvode_solver.h"
#include "solvers/genalpha/genalpha_solver.h"
#include "solvers/ida/ida_solver.h"

namespace shotdyn {

std::vector<std::string> SolverNames() { return {"ida-klu", "ida-dense", "cvode-klu", "arkode-dopri5", "genalpha"}; }

std::unique_ptr<Solver> CreateSolver(const std::string& name, const SolverOptions& options) {
  if (name == "ida-klu") return std::make_unique<IdaSolver>(IdaLinearSolverKind::kKlu, options);
  if (name == "ida-dense") return std::make_unique<IdaSolver>(IdaLinearSolverKind::kDense, options);
  if (name == CvodeSolver::Name()) return std::make_unique<CvodeSolver>(options);
  if (name == ArkodeSolver::Name()) return std::make_unique<ArkodeSolver>(options);
  if (name == GenAlphaSolver::Name()) return std::make_unique<GenAlphaSolver>(options);
  std::string accepted;
  for (const auto& known : SolverNames()) accepted += (accepted.empty() ? "" : ", ") + ("'" + known + "'");
  throw std::invalid_argument("unknown solver '" + name + "': expected one of " + accepted);
}

}  // namespace shotdyn
