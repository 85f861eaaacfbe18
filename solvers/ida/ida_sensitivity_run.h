#pragma once
// Forward sensitivities with IDAS (private part of solvers/ida): IDASensInit on an IDAS
// memory, the sensitivity residual callback's work, and reading s_i at outputs.
// Staggered corrector: the sensitivity systems are solved after the state's Newton
// iteration has converged, with the same Newton matrix (the KLU factorisation).

#include <idas/idas.h>
#include <nvector/nvector_serial.h>

#include <vector>

#include "solvers/ida/ida_sensitivity.h"

namespace shotdyn::ida_sensitivity {

class Run {
 public:
  /// IDASensInit(IDA_STAGGERED) with `residual` (a trampoline to Residual below),
  /// IDASensEEtolerances with pbar_i = ParameterScale(i) (or the state's tolerances times the
  /// request's tolerance_factor, IDASensSVtolerances), IDASetSensErrCon. Throws
  /// sundials::SundialsError.
  /// `rtol`, `atol`: the state's tolerances (for a tolerance_factor other than 1).
  Run(void* ida, SUNContext context, const SensitivityRequest& request, double t0, N_Vector y_template,
      IDASensResFn residual, double rtol, N_Vector atol);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// The sensitivity residual for IDAS (0 ok, > 0 recoverable, < 0 fatal).
  /// `residual`: IDAS' resval, F at (t, y, y').
  int Residual(sunrealtype t, N_Vector y, N_Vector yp, N_Vector residual, N_Vector* ys, N_Vector* yps,
               N_Vector* rs) const;
  /// Hands s_i(t) to the request's observer: after IDASolve (IDAGetSens), or at t0
  /// (`initial`: the consistent values of IDACalcIC when it ran, the given ones otherwise).
  /// Returns IDAS's flag (< 0: failure).
  int Observe(void* ida, double t, bool initial);

 private:
  SensitivityRequest request_;
  int count_ = 0;
  size_t n_ = 0;
  N_Vector* ys_ = nullptr;
  N_Vector* yps_ = nullptr;
  std::vector<double> pbar_;
  N_Vector* atol_s_ = nullptr;  // the sensitivities' absolute tolerances (tolerance_factor ≠ 1)
};

}  // namespace shotdyn::ida_sensitivity
