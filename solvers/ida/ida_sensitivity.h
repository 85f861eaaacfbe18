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

struct SensitivityRequest {
  const SensitivitySystem* system = nullptr;  ///< null: no sensitivities (a plain run)
  SensitivityObserver observer;
  /// Sensitivities in the local error test (IDASetSensErrCon): steps are then chosen for
  /// them too, so they are as accurate as the state; off, they ride on the state's steps.
  bool error_control = true;
};

}  // namespace shotdyn
