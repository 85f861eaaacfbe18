#pragma once
// Cheaper per-step vector work for the SUNDIALS integrators on serial vectors (issue 17).
// Private to solvers/.
//
// Profiled on the fired round (160 + 48 elements, ida-klu, perf): about 13 % of the run
// was N_VWSqrSumLocal_Serial, the weighted sum of squares under every WRMS norm (the error
// test, the Newton convergence test and IDA's tolsf check, about six per step). Its loop
// adds into one accumulator, so every element waits for the previous addition. And the
// linear combinations of IDA's predictor and history update ran as chains of N_VLinearSum
// (another ≈ 10 %), because SUNDIALS leaves the serial vector's fused operations off.

#include <nvector/nvector_serial.h>

namespace shotdyn::sundials {

/// Turns on `v`'s fused vector operations and replaces its WRMS norms (plain and masked)
/// with ones that sum in independent partial sums. Call it on the vector handed to the
/// integrator's Init, before Init: every vector the integrator clones copies these operations.
/// Only the order of the floating-point additions changes (results differ in rounding).
/// Throws SundialsError if SUNDIALS refuses.
void UseFastSerialOps(N_Vector v);

}  // namespace shotdyn::sundials
