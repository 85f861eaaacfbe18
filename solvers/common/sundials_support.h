#pragma once
// SUNDIALS-typed pieces the SUNDIALS-based solvers share (ida-klu, ida-dense, cvode-klu,
// arkode-dopri5, and genalpha's KLU): views of serial vectors, the callback return
// convention, failure diagnostics gathered in callbacks and the error handler that fills
// them, flag names, and the set-up of tolerance vectors, CSC matrices and KLU.
// Private to solvers/. What differs between the integrators (their memory, options,
// statistics and return codes) stays in each solver's .cpp.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <span>
#include <string>
#include <type_traits>

#include "lib/dae/dae_system.h"
#include "lib/solve/solver.h"
#include "solvers/common/sundials_handles.h"

namespace shotdyn::sundials {

// CscPattern's arrays are copied straight into SUNDIALS' sparse matrix, and N_Vector data
// is viewed as double: both need the types to agree exactly.
static_assert(std::is_same_v<sunindextype, CscPattern::Index>, "sunindextype must be 64-bit (see NOTES.md)");
static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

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

/// What went wrong in a run, in the callbacks' and SUNDIALS' words: assigned only on failure
/// paths, appended to SolverSummary::message when the run fails.
struct CallbackDiagnostics {
  std::string sundials_error;  ///< last error message SUNDIALS sent to the handler
  std::string callback_error;  ///< exception text from the residual (right-hand side) or Jacobian
  std::string nonfinite;       ///< where a NaN/Inf was last produced
  /// The non-empty ones, in that order, joined by "; ".
  [[nodiscard]] std::string Text() const;
};

/// Error handler (IDAErrHandlerFn, CVErrHandlerFn, ARKErrHandlerFn) that replaces SUNDIALS'
/// printing to stderr: keeps the last message in CallbackDiagnostics::sundials_error, with
/// `eh_data` the CallbackDiagnostics. `warning_code` (IDA_WARNING, CV_WARNING, ARK_WARNING)
/// is ignored.
template <int warning_code>
void ErrorHandlerCallback(int error_code, const char* module, const char* function, char* msg,
                          void* eh_data) noexcept {
  if (error_code == warning_code) return;
  auto& diagnostics = *static_cast<CallbackDiagnostics*>(eh_data);
  try {
    diagnostics.sundials_error = std::string(module != nullptr ? module : "SUNDIALS") + "/" +
                                 (function != nullptr ? function : "?") + ": " + (msg != nullptr ? msg : "");
  } catch (...) {
  }
}

/// The name of a return flag from `get_name` (IDAGetReturnFlagName, CVodeGetReturnFlagName,
/// ERKStepGetReturnFlagName: a string SUNDIALS mallocs), or "flag N".
[[nodiscard]] std::string FlagName(char* (*get_name)(long int), int flag);

/// A serial vector holding `values`. Throws SundialsError.
[[nodiscard]] Vector MakeSerialVector(std::span<const double> values, const Context& context);

/// The absolute tolerance of every component from its kind (solver_support::AbsoluteTolerances),
/// `multiplier_atol` for the algebraic ones, as the vector the *SVtolerances calls copy.
[[nodiscard]] Vector MakeToleranceVector(const DaeSystem& system, const SolverOptions& options,
                                         double multiplier_atol, const Context& context);

/// Writes `pattern`'s column pointers and row indices into the CSC matrix `matrix`. Needed at
/// creation, and again before every Jacobian evaluation when the integrator zeroes the matrix
/// first: SUNMatZero clears a sparse matrix's index arrays too (NOTES.md).
void WritePattern(const CscPattern& pattern, SUNMatrix matrix);

/// A CSC matrix with `pattern`'s shape and its pattern written. The KLU solver analyses the
/// pattern on its first setup and only refactors afterwards, so it must hold for the whole run.
[[nodiscard]] Matrix MakeSparseMatrix(const CscPattern& pattern, const Context& context);

/// KLU on `matrix` (from MakeSparseMatrix), with the fill-reducing ordering 0 AMD, 1 COLAMD or
/// 2 natural (SolverOptions::klu_ordering); `like` is a vector of the system's size.
[[nodiscard]] LinearSolver MakeKluSolver(N_Vector like, const Matrix& matrix, int ordering, const Context& context);

}  // namespace shotdyn::sundials
