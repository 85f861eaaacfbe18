#pragma once
// C callbacks shared by the SUNDIALS ODE integrators (CVODE, ARKODE): right-hand side
// f(t, y) = −F(t, y, 0)/D, its Jacobian on the DAE's CSC pattern, and an error handler.
// Private to solvers/; no exception crosses a callback.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <span>
#include <string>

#include "solvers/common/solver_support.h"

namespace shotdyn::ode_callbacks {

struct CallbackData {
  const solver_support::OdeForm* ode = nullptr;
  size_t n = 0;
  std::string callback_error;  // exception text from the right-hand side or Jacobian
  std::string sundials_error;  // last error message SUNDIALS sent to the handler
  std::string nonfinite;       // where a NaN/Inf was last produced
};

inline std::span<const double> ConstView(N_Vector v, size_t n) { return {N_VGetArrayPointer(v), n}; }
inline std::span<double> View(N_Vector v, size_t n) { return {N_VGetArrayPointer(v), n}; }

/// SUNDIALS' callback convention: 0 ok, > 0 recoverable (step is cut), < 0 fatal.
inline int ToSundials(EvalStatus status) {
  switch (status) {
    case EvalStatus::kOk: return 0;
    case EvalStatus::kRecoverable: return 1;
    case EvalStatus::kFatal: return -1;
  }
  return -1;
}

inline void Record(std::string& out, const std::string& what) noexcept {
  try {
    out = what;
  } catch (...) {
  }
}

inline std::ptrdiff_t FirstNonFinite(std::span<const double> values) {
  const auto it = std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
  return it == values.end() ? -1 : it - values.begin();
}

inline int RhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  try {
    const std::span<double> out = View(ydot, data.n);
    const EvalStatus status = data.ode->Rhs(t, ConstView(y, data.n), out);
    if (status != EvalStatus::kOk) return ToSundials(status);
    if (const auto bad = FirstNonFinite(out); bad >= 0) {
      Record(data.nonfinite, "right-hand side produced a non-finite value at t = " + solver_support::FormatDouble(t) +
                                 " s (entry " + std::to_string(bad) + ")");
      return 1;  // let the integrator cut the step
    }
    return 0;
  } catch (const std::exception& e) {
    Record(data.callback_error, "right-hand side threw at t = " + solver_support::FormatDouble(t) + " s: " + e.what());
  } catch (...) {
    Record(data.callback_error, "right-hand side threw an unknown exception");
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
    std::copy(pattern.ColumnPointers().begin(), pattern.ColumnPointers().end(), SUNSparseMatrix_IndexPointers(jac));
    std::copy(pattern.RowIndices().begin(), pattern.RowIndices().end(), SUNSparseMatrix_IndexValues(jac));
    const std::span<double> values{SUNSparseMatrix_Data(jac), static_cast<size_t>(pattern.NonZeros())};
    const EvalStatus status = data.ode->Jacobian(t, ConstView(y, data.n), values);
    if (status != EvalStatus::kOk) return ToSundials(status);
    if (const auto bad = FirstNonFinite(values); bad >= 0) {
      Record(data.nonfinite, "Jacobian produced a non-finite value at t = " + solver_support::FormatDouble(t) + " s");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    Record(data.callback_error, "Jacobian threw at t = " + solver_support::FormatDouble(t) + " s: " + e.what());
  } catch (...) {
    Record(data.callback_error, "Jacobian threw an unknown exception");
  }
  return -1;
}

/// Replaces SUNDIALS' printing to stderr; `warning_code` (CV_WARNING, ARK_WARNING) is ignored.
template <int warning_code>
void ErrorHandlerCallback(int error_code, const char* module, const char* function, char* msg,
                          void* eh_data) noexcept {
  if (error_code == warning_code) return;
  auto& data = *static_cast<CallbackData*>(eh_data);
  try {
    data.sundials_error = std::string(module != nullptr ? module : "SUNDIALS") + "/" +
                          (function != nullptr ? function : "?") + ": " + (msg != nullptr ? msg : "");
  } catch (...) {
  }
}

inline std::string Diagnostics(const CallbackData& data) {
  std::string text;
  for (const std::string* part : {&data.sundials_error, &data.callback_error, &data.nonfinite})
    if (!part->empty()) text += (text.empty() ? "" : "; ") + *part;
  return text;
}

}  // namespace shotdyn::ode_callbacks
