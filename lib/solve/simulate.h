#pragma once
// The core of every run: the system's consistent initial state at t0, then one Solve
// through the output times, each output handed to the observer (issue 13's one
// `Simulate(model, solver, times, observer)`; the case pipeline, models/output/case_run.h,
// and the Python module build on it).

#include <span>

#include "lib/dae/dae_system.h"
#include "lib/solve/solver.h"

namespace shotdyn {

/// Integrates `system` from its InitialState(t0) through `output_times` (strictly
/// increasing, all > t0). Throws what Solve throws (std::invalid_argument for bad input).
[[nodiscard]] SolverSummary Simulate(const DaeSystem& system, Solver& solver, std::span<const double> output_times,
                                     const OutputObserver& observer, double t0 = 0.0);

}  // namespace shotdyn
