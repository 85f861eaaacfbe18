#pragma once
// Whether the case's solver (run.solver) can take the model built from it, asked before
// anything is written: an ODE-form solver refuses constraint multipliers.

#include <string>

#include "lib/dae/dae_system.h"
#include "lib/io/case_spec.h"

namespace shotdyn {

/// Empty when spec.run.solver can integrate `model`; otherwise the message
/// "<source>: solver '<name>' cannot take this case: <why>", with a hint on where
/// multipliers come from. Throws std::invalid_argument for an unknown solver.
[[nodiscard]] std::string CaseSolverRefusal(const CaseSpec& spec, const DaeSystem& model);

}  // namespace shotdyn
