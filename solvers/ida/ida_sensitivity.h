#pragma once
// Forward sensitivities with IDAS (public part, no SUNDIALS types): what IdaSolver is asked
// to integrate besides the state, and how the sensitivities are handed back.

#include <functional>
#include <span>

#include "lib/dae/sensitivity_system.h"

namespace shotdyn {

/// Receives s_i = ∂y/∂p_i and s'_i (every parameter) at t0 and at each output time, just
/// before the state's OutputObserver is called for the same time.
using SensitivityObserver = std::function<void(double t, std::span<const std::span<const double>> s,
                                               std::span<const std::span<const double>> sp)>;

/// IDAS' counters of the sensitivity part of a run (updated at every output).
struct SensitivityStatistics {
  long residual_calls = 0;        ///< sensitivity residual callbacks (each for all parameters)
  long newton_iterations = 0;     ///< staggered corrector iterations
  long convergence_failures = 0;  ///< of the staggered corrector
  long error_test_failures = 0;   ///< steps rejected by the sensitivities' error test
};

struct SensitivityRequest {
  const SensitivitySystem* system = nullptr;  ///< null: no sensitivities (a plain run)
  SensitivityObserver observer;
  /// Sensitivities in the local error test (IDASetSensErrCon): steps are then chosen for
  /// them too, so they are as accurate as the state; off, they ride on the state's steps.
  bool error_control = true;
  /// The sensitivities' tolerances are this factor times the state's (rtol, atol / pbar_i;
  /// IDASensSVtolerances); 1 is IDAS' estimated tolerances (IDASensEEtolerances).
  double tolerance_factor = 1.0;
  SensitivityStatistics* statistics = nullptr;  ///< filled at every output when not null
  /// IDA_SIMULTANEOUS (the sensitivities in the state's Newton iteration) instead of
  /// IDA_STAGGERED (solved after it has converged, the default); measured: docs/solvers.md.
  bool simultaneous = false;
};

}  // namespace shotdyn
