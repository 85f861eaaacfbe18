#include "solvers/solver_factory.h"

#include <stdexcept>

namespace shotdyn {

std::vector<std::string> SolverNames() { return {}; }

std::unique_ptr<Solver> CreateSolver(const std::string& name, const SolverOptions&) {
  throw std::invalid_argument("unknown solver '" + name + "'");
}

}  // namespace shotdyn
