#include "lib/solve/simulate.h"

#include <vector>

namespace shotdyn {

SolverSummary Simulate(const DaeSystem& system, Solver& solver, std::span<const double> output_times,
                       const OutputObserver& observer, double t0) {
  std::vector<double> y0(static_cast<size_t>(system.Size())), yp0(y0.size());
  system.InitialState(t0, y0, yp0);
  return solver.Solve(system, t0, y0, yp0, output_times, observer);
}

}  // namespace shotdyn
