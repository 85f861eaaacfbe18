#pragma once
// Creates an integrator by name. Only solvers/ includes SUNDIALS headers.

#include <memory>
#include <string>
#include <vector>

#include "lib/solve/solver.h"

namespace shotdyn {

/// Names accepted by CreateSolver: "ida-klu", "ida-dense", "cvode-klu", "arkode-dopri5", "genalpha".
[[nodiscard]] std::vector<std::string> SolverNames();
/// Throws std::invalid_argument naming the accepted solvers if `name` is unknown.
[[nodiscard]] std::unique_ptr<Solver> CreateSolver(const std::string& name, const SolverOptions& options);

}  // namespace shotdyn
