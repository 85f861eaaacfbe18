#pragma once
// C callbacks shared by the SUNDIALS ODE integrators (CVODE, ARKODE): right-hand side
// f(t, y) = −F(t, y, 0)/D and its Jacobian on the DAE's CSC pattern. The error handler is
// sundials::ErrorHandlerCallback. Private to solvers/; no exception crosses a callback.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <exception>
#include <span>
#include <string>

#include "solvers/common/solver_support.h"
#include "solvers/common/sundials_support.h"

namespace shotdyn::ode_callbacks {

/// user_data of the callbacks; `diagnostics` is also the error handler's eh_data.
struct CallbackData {
  const solver_support::OdeForm* ode = nullptr;
  size_t n = 0;
  sundials::CallbackDiagnostics diagnostics;
};

inline void Record(std::string& out, const std::string& what) noexcept {
  try {
    out = what;
  } catch (...) {
  }
}

inline int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  try {
    const std::span<double> out = sundials::View(ydot, data.n);
    const EvalStatus status = data.ode->Rhs(t, sundials::ConstView(y, data.n), out);
    if (status != EvalStatus::kOk) return sundials::ToSundials(status);
    if (const auto bad = solver_support::FirstNonFinite(out); bad >= 0) {
      Record(data.diagnostics.nonfinite, "right-hand side produced a non-finite value at t = " +
                                             solver_support::MessageNumber(t) + " s (entry " +
                                             std::to_string(bad) + ")");
      return 1;  // let the integrator cut the step
    }
    return 0;
  } catch (const std::exception& e) {
    Record(data.diagnostics.callback_error,
           "right-hand side threw at t = " + solver_support::MessageNumber(t) + " s: " + e.what());
  } catch (...) {
    Record(data.diagnostics.callback_error, "right-hand side threw an unknown exception");
  }
  return -1;
}

/// ∂f/∂y on the DAE's pattern (CVLsJacFn signature).
inline int JacobianCallback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                            N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  try {
    const CscPattern& pattern = data.ode->Pattern();
    // CVODE zeroes the matrix first, which for a sparse matrix clears the column pointers
    // and row indices too (NOTES.md): restore the whole pattern every time.
    sundials::WritePattern(pattern, jac);
    const std::span<double> values{SUNSparseMatrix_Data(jac), static_cast<size_t>(pattern.NonZeros())};
    const EvalStatus status = data.ode->Jacobian(t, sundials::ConstView(y, data.n), values);
    if (status != EvalStatus::kOk) return sundials::ToSundials(status);
    if (const auto bad = solver_support::FirstNonFinite(values); bad >= 0) {
      Record(data.diagnostics.nonfinite,
             "Jacobian produced a non-finite value at t = " + solver_support::MessageNumber(t) + " s");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    Record(data.diagnostics.callback_error,
           "Jacobian threw at t = " + solver_support::MessageNumber(t) + " s: " + e.what());
  } catch (...) {
    Record(data.diagnostics.callback_error, "Jacobian threw an unknown exception");
  }
  return -1;
}

}  // namespace shotdyn::ode_callbacks
