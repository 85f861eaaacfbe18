#pragma once
// What a failed IDA run's message says in model terms: a state component's label and the
// likely cause of the failure. Private to solvers/ida (SUNDIALS types in the signatures).

#include <cstddef>
#include <string>

#include "lib/dae/dae_system.h"
#include "solvers/common/sundials_handles.h"

namespace shotdyn {

/// The component's name (DaeSystem::ComponentName), or "component i" when it has none.
[[nodiscard]] std::string ComponentLabel(const DaeSystem& system, std::ptrdiff_t i);

/// Where a failed run's trouble most likely is, in model terms. After error-test failures or
/// a spent step budget: the differential component with the largest weighted local error
/// estimate (the one forcing the steps down; IDA's guide suggests IDAGetErrWeights and
/// IDAGetEstLocalErrors for this). After a failed factorisation with constraints: that
/// the constraints are probably redundant or contradictory. Empty when it cannot tell.
[[nodiscard]] std::string LikelyCause(int flag, void* ida, const DaeSystem& system, const sundials::Context& context);

}  // namespace shotdyn
