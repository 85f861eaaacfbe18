#include "solvers/ida/ida_solver.h"

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "solvers/common/sundials_handles.h"
#include "solvers/common/timed_linear_solver.h"

namespace shotdyn {
namespace {

// CscPattern's arrays are copied straight into SUNDIALS' sparse matrix, and
// N_Vector data is viewed as double: both need the types to agree exactly.
static_assert(std::is_same_v<sunindextype, CscPattern::Index>, "sunindextype must be 64-bit (see NOTES.md)");
static_assert(std::is_same_v<sunrealtype, double>, "SUNDIALS must be built in double precision");

struct IdaMemoryDeleter {
  void operator()(void* memory) const noexcept { IDAFree(&memory); }
};
using IdaMemory = sundials::UniqueHandle<void*, IdaMemoryDeleter>;

// Multipliers have no common unit and are algebraic: IDASetSuppressAlg leaves them
// out of the local error test, but IDA's Newton convergence test and IDACalcIC
// still weight them by 1/(rtol |λ| + atol). A large atol keeps those tests driven
// by the differential components, whose accuracy the multipliers only serve.
constexpr double kMultiplierAtol = 1e6;

/// Shared with the C callbacks through IDA's user_data / eh_data pointers.
struct CallbackData {
  const DaeSystem* system = nullptr;
  const CscPattern* pattern = nullptr;
  size_t n = 0;
  IdaLinearSolverKind kind = IdaLinearSolverKind::kKlu;
  std::vector<double> jacobian_values;  // dense variant: pattern values before scattering
  // Failure-path diagnostics (assigned only when something went wrong).
  std::string callback_error;      // exception text from the residual or Jacobian
  std::string sundials_error;      // last error message IDA sent to the error handler
  std::string nonfinite;           // where a NaN/Inf was last produced
  double residual_s = 0.0;         // time in the residual callback
  double jacobian_s = 0.0;         // time in the Jacobian callback (evaluation and copy into IDA's matrix)
  // Stopping on request (SolverOptions::interrupt, max_wall_time_s): polled at every
  // residual evaluation, i.e. several times per internal step and during IDACalcIC.
  // A stop makes the residual fail unrecoverably, so IDA returns at once with the
  // last completed step; `stop` tells that apart from a real residual failure.
  const std::atomic<bool>* interrupt = nullptr;
  bool has_deadline = false;
  std::chrono::steady_clock::time_point deadline;
  TerminationReason stop = TerminationReason::kSuccess;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Adds the time from construction to destruction to `total`.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { total_ += SecondsSince(start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

/// True (and `data.stop` set) once an interrupt is flagged or the wall-clock budget is spent.
bool StopRequested(CallbackData& data) noexcept {
  if (data.stop != TerminationReason::kSuccess) return true;
  if (data.interrupt != nullptr && data.interrupt->load(std::memory_order_relaxed))
    data.stop = TerminationReason::kInterrupted;
  else if (data.has_deadline && std::chrono::steady_clock::now() >= data.deadline)
    data.stop = TerminationReason::kWallClockLimit;
  return data.stop != TerminationReason::kSuccess;
}

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string FlagName(int flag) {
  char* name = IDAGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string result = name != nullptr ? name : ("flag " + std::to_string(flag));
  std::free(name);
  return result;
}

std::span<const double> ConstView(N_Vector v, size_t n) { return {N_VGetArrayPointer(v), n}; }
std::span<double> View(N_Vector v, size_t n) { return {N_VGetArrayPointer(v), n}; }

/// SUNDIALS' callback convention: 0 ok, > 0 recoverable (step is cut), < 0 fatal.
int ToSundials(EvalStatus status) {
  switch (status) {
    case EvalStatus::kOk: return 0;
    case EvalStatus::kRecoverable: return 1;
    case EvalStatus::kFatal: return -1;
  }
  return -1;
}

std::ptrdiff_t FirstNonFinite(std::span<const double> values) {
  const auto it = std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
  return it == values.end() ? -1 : it - values.begin();
}

// The recorders run only on failure paths; they must not let bad_alloc escape into C.
void RecordException(std::string& out, const char* where, double t, const char* what) noexcept {
  try {
    out = std::string(where) + " threw at t = " + FormatDouble(t) + " s: " + what;
  } catch (...) {
  }
}

// `what` names the entry in model terms (DaeSystem::ComponentName), e.g. "row of rod.node[5].vy".
void RecordNonFinite(CallbackData& data, const char* where, double t, const std::string& what) noexcept {
  try {
    data.nonfinite = std::string(where) + " produced a non-finite value at t = " + FormatDouble(t) + " s (" + what +
                     ")";
  } catch (...) {
  }
}

std::string ComponentLabel(const DaeSystem& system, std::ptrdiff_t i) {
  const std::string name = system.ComponentName(static_cast<int>(i));
  return name.empty() ? "component " + std::to_string(i) : name;
}

/// The Jacobian entry k of `pattern` as "∂F[row name]/∂y[column name]".
std::string JacobianEntryLabel(const DaeSystem& system, const CscPattern& pattern, std::ptrdiff_t k) {
  const auto col_ptrs = pattern.ColumnPointers();
  const auto column = std::upper_bound(col_ptrs.begin(), col_ptrs.end(), k) - col_ptrs.begin() - 1;
  const auto row = pattern.RowIndices()[static_cast<size_t>(k)];
  return "entry " + std::to_string(k) + ": row of " + ComponentLabel(system, row) + ", column " +
         ComponentLabel(system, column);
}

int ResidualCallback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (StopRequested(data)) return -1;
  const ScopedTimer timer(data.residual_s);
  try {
    const std::span<double> residual = View(r, data.n);
    const EvalStatus status = data.system->Residual(t, ConstView(y, data.n), ConstView(yp, data.n), residual);
    if (status != EvalStatus::kOk) return ToSundials(status);
    // A NaN residual would otherwise poison the Newton iteration; let IDA cut the step.
    if (const auto bad = FirstNonFinite(residual); bad >= 0) {
      RecordNonFinite(data, "residual", t, "entry " + std::to_string(bad) + ": row of " + ComponentLabel(*data.system, bad));
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    RecordException(data.callback_error, "residual", t, e.what());
  } catch (...) {
    RecordException(data.callback_error, "residual", t, "unknown exception");
  }
  return -1;
}

// J = ∂F/∂y + cj ∂F/∂y' on the system's fixed CSC pattern.
int JacobianCallback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector /*r*/, SUNMatrix jac,
                     void* user_data, N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  const ScopedTimer timer(data.jacobian_s);
  try {
    const CscPattern& pattern = *data.pattern;
    const auto nnz = static_cast<size_t>(pattern.NonZeros());
    std::span<double> values;
    if (data.kind == IdaLinearSolverKind::kKlu) {
      // IDA calls SUNMatZero before this, which for a sparse matrix clears the column
      // pointers and row indices too: restore the whole pattern every time.
      std::copy(pattern.ColumnPointers().begin(), pattern.ColumnPointers().end(),
                SUNSparseMatrix_IndexPointers(jac));
      std::copy(pattern.RowIndices().begin(), pattern.RowIndices().end(), SUNSparseMatrix_IndexValues(jac));
      values = {SUNSparseMatrix_Data(jac), nnz};
    } else {
      values = data.jacobian_values;
    }
    const EvalStatus status = data.system->Jacobian(t, ConstView(y, data.n), ConstView(yp, data.n), cj, values);
    if (status != EvalStatus::kOk) return ToSundials(status);
    if (const auto bad = FirstNonFinite(values); bad >= 0) {
      RecordNonFinite(data, "Jacobian", t, JacobianEntryLabel(*data.system, pattern, bad));
      return 1;
    }
    if (data.kind == IdaLinearSolverKind::kDense) {
      // Column-major dense storage, already zeroed by IDA; the pattern has no duplicates.
      sunrealtype** columns = SUNDenseMatrix_Cols(jac);
      const auto col_ptrs = pattern.ColumnPointers();
      const auto rows = pattern.RowIndices();
      for (size_t col = 0; col < data.n; ++col)
        for (auto k = col_ptrs[col]; k < col_ptrs[col + 1]; ++k)
          columns[col][rows[static_cast<size_t>(k)]] = values[static_cast<size_t>(k)];
    }
    return 0;
  } catch (const std::exception& e) {
    RecordException(data.callback_error, "Jacobian", t, e.what());
  } catch (...) {
    RecordException(data.callback_error, "Jacobian", t, "unknown exception");
  }
  return -1;
}

// Replaces SUNDIALS' own printing to stderr; the message ends up in SolverSummary::message.
void ErrorHandlerCallback(int error_code, const char* module, const char* function, char* msg,
                          void* eh_data) noexcept {
  if (error_code == IDA_WARNING) return;
  auto& data = *static_cast<CallbackData*>(eh_data);
  try {
    data.sundials_error = std::string(module != nullptr ? module : "IDA") + "/" +
                          (function != nullptr ? function : "?") + ": " + (msg != nullptr ? msg : "");
  } catch (...) {
  }
}

TerminationReason ReasonFor(int flag) {
  switch (flag) {
    case IDA_TOO_MUCH_WORK: return TerminationReason::kTooMuchWork;
    case IDA_ERR_FAIL: return TerminationReason::kErrorTestFailures;
    case IDA_CONV_FAIL:
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
    case IDA_NLS_SETUP_FAIL:
    case IDA_NLS_FAIL:
    case IDA_CONSTR_FAIL: return TerminationReason::kConvergenceFailures;
    case IDA_RES_FAIL:
    case IDA_REP_RES_ERR:
    case IDA_FIRST_RES_FAIL: return TerminationReason::kResidualFailure;
    default:
      // IDA_TOO_MUCH_ACC (tolerances below what double precision can deliver),
      // IDA_ILL_INPUT, IDA_MEM_FAIL, ...: the run was set up wrongly.
      return TerminationReason::kSetupFailure;
  }
}

void CollectStatistics(void* ida, SolverSummary& summary) {
  long residual = 0;
  long linear_residual = 0;  // finite-difference Jacobian residuals: 0 with the exact Jacobian
  int order = 0;
  IDAGetNumSteps(ida, &summary.steps);
  IDAGetNumResEvals(ida, &residual);
  IDAGetNumLinResEvals(ida, &linear_residual);
  summary.residual_evaluations = residual + linear_residual;
  IDAGetNumJacEvals(ida, &summary.jacobian_evaluations);
  IDAGetNumLinSolvSetups(ida, &summary.linear_setups);
  IDAGetNumNonlinSolvIters(ida, &summary.newton_iterations);
  IDAGetNumErrTestFails(ida, &summary.error_test_failures);
  IDAGetNumNonlinSolvConvFails(ida, &summary.convergence_failures);
  IDAGetLastOrder(ida, &order);
  summary.order_last = order;
  IDAGetLastStep(ida, &summary.step_last_s);
}

/// Where a failed run's trouble most likely is, in model terms. After error-test failures or
/// a spent step budget: the differential component with the largest weighted local error
/// estimate (the one forcing the steps down; IDA's guide suggests IDAGetErrWeights and
/// IDAGetEstLocalErrors for this). After a failed factorisation with constraints: that
/// the constraints are probably redundant or contradictory. Empty when it cannot tell.
std::string LikelyCause(int flag, void* ida, const DaeSystem& system, const sundials::Context& context) {
  if ((flag == IDA_LSETUP_FAIL || flag == IDA_LSOLVE_FAIL) && system.HasAlgebraic())
    return "the Newton matrix could not be factored; with constraint pins or spin drives this usually means "
           "constraints that cannot all be met (redundant or contradictory ones on the same node)";
  if (flag != IDA_ERR_FAIL && flag != IDA_TOO_MUCH_WORK) return {};  // estimates are stale after a Newton failure
  try {
    const auto n = static_cast<sunindextype>(system.Size());
    const sundials::Vector weights = sundials::MakeSerialVector(n, context);
    const sundials::Vector errors = sundials::MakeSerialVector(n, context);
    if (IDAGetErrWeights(ida, weights.Get()) < 0 || IDAGetEstLocalErrors(ida, errors.Get()) < 0) return {};
    const auto w = ConstView(weights.Get(), static_cast<size_t>(n));
    const auto e = ConstView(errors.Get(), static_cast<size_t>(n));
    std::ptrdiff_t worst = -1;
    double worst_value = 0.0;
    for (size_t i = 0; i < w.size(); ++i) {
      if (system.IsAlgebraic(static_cast<int>(i))) continue;  // kept out of the error test
      const double value = std::abs(e[i] * w[i]);
      if (std::isfinite(value) && value > worst_value) {
        worst_value = value;
        worst = static_cast<std::ptrdiff_t>(i);
      }
    }
    if (worst < 0) return {};
    return "the step size is limited most by " + ComponentLabel(system, worst) +
           " (weighted local error estimate " + FormatDouble(worst_value) + "; 1 = at its tolerance)";
  } catch (...) {
    return {};  // a diagnostic must not turn a reported failure into a crash
  }
}

std::string Diagnostics(const CallbackData& data) {
  std::string text;
  for (const std::string* part : {&data.sundials_error, &data.callback_error, &data.nonfinite})
    if (!part->empty()) text += (text.empty() ? "" : "; ") + *part;
  return text;
}

void RequirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("SolverOptions::") + name + " = " + FormatDouble(value) +
                                ": expected a finite value > 0");
}

void RequireNonNegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("SolverOptions::") + name + " = " + FormatDouble(value) +
                                ": expected a finite value >= 0");
}

void ValidateProblem(const DaeSystem& system, double t0, std::span<const double> y0, std::span<const double> yp0,
                     std::span<const double> output_times) {
  const int n = system.Size();
  if (n <= 0) throw std::invalid_argument("DaeSystem::Size() = " + std::to_string(n) + ": expected > 0");
  const auto size = static_cast<size_t>(n);
  if (system.Kinds().size() != size)
    throw std::invalid_argument("DaeSystem::Kinds() has " + std::to_string(system.Kinds().size()) +
                                " entries, expected Size() = " + std::to_string(n));
  const CscPattern& pattern = system.JacobianPattern();
  if (pattern.Rows() != n || pattern.ColumnPointers().size() != size + 1 || pattern.NonZeros() <= 0)
    throw std::invalid_argument("DaeSystem::JacobianPattern() is " + std::to_string(pattern.Rows()) + " x " +
                                std::to_string(pattern.Cols()) + " with " + std::to_string(pattern.NonZeros()) +
                                " non-zeros, expected " + std::to_string(n) + " x " + std::to_string(n) +
                                " with at least one");
  if (y0.size() != size || yp0.size() != size)
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) + " values and " +
                                std::to_string(yp0.size()) + " derivatives, expected " + std::to_string(n));
  if (!std::isfinite(t0)) throw std::invalid_argument("t0 = " + FormatDouble(t0) + ": expected a finite time");
  if (output_times.empty()) throw std::invalid_argument("output_times is empty: expected at least one time > t0");
  double previous = t0;
  for (size_t i = 0; i < output_times.size(); ++i) {
    if (!(output_times[i] > previous) || !std::isfinite(output_times[i]))
      throw std::invalid_argument("output_times[" + std::to_string(i) + "] = " + FormatDouble(output_times[i]) +
                                  ": expected finite, strictly increasing times after t0 = " + FormatDouble(t0));
    previous = output_times[i];
  }
}

}  // namespace

IdaSolver::IdaSolver(IdaLinearSolverKind kind, const SolverOptions& options)
    : kind_(kind), options_(options), name_(kind == IdaLinearSolverKind::kKlu ? "ida-klu" : "ida-dense") {
  RequirePositive(options.rtol, "rtol");
  RequirePositive(options.atol_position_m, "atol_position_m");
  RequirePositive(options.atol_velocity_m_s, "atol_velocity_m_s");
  RequirePositive(options.atol_orientation, "atol_orientation");
  RequirePositive(options.atol_angular_velocity_rad_s, "atol_angular_velocity_rad_s");
  RequireNonNegative(options.initial_step_s, "initial_step_s");
  RequireNonNegative(options.max_step_s, "max_step_s");
  RequireNonNegative(options.max_wall_time_s, "max_wall_time_s");
  if (options.max_order < 1 || options.max_order > 5)
    throw std::invalid_argument("SolverOptions::max_order = " + std::to_string(options.max_order) +
                                ": expected 1..5 (BDF orders IDA supports)");
  if (options.max_steps <= 0)
    throw std::invalid_argument("SolverOptions::max_steps = " + std::to_string(options.max_steps) +
                                ": expected > 0");
}

SolverSummary IdaSolver::Solve(const DaeSystem& system, double t0, std::span<const double> y0,
                               std::span<const double> yp0, std::span<const double> output_times,
                               const OutputObserver& observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  ValidateProblem(system, t0, y0, yp0, output_times);

  SolverSummary summary;
  summary.solver = name_;
  summary.t_reached_s = t0;

  const CscPattern& pattern = system.JacobianPattern();
  const auto n = static_cast<sunindextype>(system.Size());
  const auto size = static_cast<size_t>(n);

  CallbackData data;
  data.system = &system;
  data.pattern = &pattern;
  data.n = size;
  data.kind = kind_;
  data.interrupt = options_.interrupt;
  // Beyond 1e9 s (31 years) there is no deadline to keep, and time_point arithmetic would overflow.
  if (options_.max_wall_time_s > 0.0 && options_.max_wall_time_s < 1e9) {
    data.has_deadline = true;
    data.deadline = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(options_.max_wall_time_s));
  }
  if (kind_ == IdaLinearSolverKind::kDense) data.jacobian_values.assign(static_cast<size_t>(pattern.NonZeros()), 0.0);

  // Declaration order is release order reversed: IDA memory first, the context last.
  sundials::Context context;
  sundials::Vector y;
  sundials::Vector yp;
  sundials::Matrix matrix;
  sundials::LinearSolver linear_solver;
  timed_linear_solver::Timings linear_timings;  // factorisation and solve times of linear_solver
  sundials::LinearSolver timed_solver;  // wraps linear_solver; released before it
  IdaMemory ida;

  const auto StopMessage = [&](TerminationReason reason, double t) {
    return (reason == TerminationReason::kWallClockLimit
                ? "stopped: the wall-clock limit of " + FormatDouble(options_.max_wall_time_s) + " s was reached"
                : std::string("stopped: interrupted")) +
           " at t = " + FormatDouble(t) + " s";
  };
  const auto finish = [&](TerminationReason reason, const std::string& what) {
    summary.reason = reason;
    if (ida) CollectStatistics(ida.Get(), summary);
    // Diagnostics of recovered trouble (a cut step after a NaN) would only confuse a success,
    // and a requested stop is not trouble (IDA reports it as a failed residual).
    const bool failed = reason != TerminationReason::kSuccess && reason != TerminationReason::kStoppedByObserver &&
                        reason != TerminationReason::kWallClockLimit && reason != TerminationReason::kInterrupted;
    const std::string details = failed ? Diagnostics(data) : std::string();
    summary.message = name_ + ": " + what + (details.empty() ? "" : " (" + details + ")");
    summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    summary.residual_time_s = data.residual_s;
    summary.jacobian_time_s = data.jacobian_s;
    summary.factorisation_time_s = linear_timings.setup_s;
    summary.linear_solve_time_s = linear_timings.solve_s;
    return summary;
  };

  try {
    using sundials::Check;
    using sundials::CheckCreated;
    context = sundials::MakeContext();
    y = sundials::MakeSerialVector(n, context);
    yp = sundials::MakeSerialVector(n, context);
    std::copy(y0.begin(), y0.end(), View(y.Get(), size).begin());
    std::copy(yp0.begin(), yp0.end(), View(yp.Get(), size).begin());

    ida = CheckCreated(IdaMemory(IDACreate(context.Get())), "IDACreate");
    Check(IDASetErrHandlerFn(ida.Get(), ErrorHandlerCallback, &data), "IDASetErrHandlerFn");
    Check(IDAInit(ida.Get(), ResidualCallback, t0, y.Get(), yp.Get()), "IDAInit");
    Check(IDASetUserData(ida.Get(), &data), "IDASetUserData");

    const sundials::Vector atol = sundials::MakeSerialVector(n, context);
    const std::span<double> atol_values = View(atol.Get(), size);
    const auto& kinds = system.Kinds();
    for (size_t i = 0; i < size; ++i) {
      switch (kinds[i]) {
        case ComponentKind::kPosition: atol_values[i] = options_.atol_position_m; break;
        case ComponentKind::kVelocity: atol_values[i] = options_.atol_velocity_m_s; break;
        case ComponentKind::kOrientation: atol_values[i] = options_.atol_orientation; break;
        case ComponentKind::kAngularVelocity: atol_values[i] = options_.atol_angular_velocity_rad_s; break;
        case ComponentKind::kMultiplier: atol_values[i] = kMultiplierAtol; break;
      }
    }
    Check(IDASVtolerances(ida.Get(), options_.rtol, atol.Get()), "IDASVtolerances");  // IDA keeps a copy

    if (kind_ == IdaLinearSolverKind::kKlu) {
      matrix = CheckCreated(sundials::Matrix(SUNSparseMatrix(n, n, pattern.NonZeros(), CSC_MAT, context.Get())),
                            "SUNSparseMatrix");
      // KLU's symbolic analysis runs on the first setup and is reused by every later
      // refactorisation: this pattern must hold for the whole run.
      std::copy(pattern.ColumnPointers().begin(), pattern.ColumnPointers().end(),
                SUNSparseMatrix_IndexPointers(matrix.Get()));
      std::copy(pattern.RowIndices().begin(), pattern.RowIndices().end(), SUNSparseMatrix_IndexValues(matrix.Get()));
      linear_solver = CheckCreated(sundials::LinearSolver(SUNLinSol_KLU(y.Get(), matrix.Get(), context.Get())),
                                   "SUNLinSol_KLU");
      Check(SUNLinSol_KLUSetOrdering(linear_solver.Get(), options_.klu_ordering), "SUNLinSol_KLUSetOrdering");
    } else {
      matrix = CheckCreated(sundials::Matrix(SUNDenseMatrix(n, n, context.Get())), "SUNDenseMatrix");
      linear_solver = CheckCreated(sundials::LinearSolver(SUNLinSol_Dense(y.Get(), matrix.Get(), context.Get())),
                                   "SUNLinSol_Dense");
    }
    linear_timings.inner = linear_solver.Get();
    timed_solver = timed_linear_solver::MakeTimed(linear_timings, context.Get());
    Check(IDASetLinearSolver(ida.Get(), timed_solver.Get(), matrix.Get()), "IDASetLinearSolver");
    Check(IDASetJacFn(ida.Get(), JacobianCallback), "IDASetJacFn");

    Check(IDASetMaxOrd(ida.Get(), options_.max_order), "IDASetMaxOrd");
    Check(IDASetDeltaCjLSetup(ida.Get(), options_.ida_delta_cj_lsetup), "IDASetDeltaCjLSetup");
    if (options_.initial_step_s > 0.0) Check(IDASetInitStep(ida.Get(), options_.initial_step_s), "IDASetInitStep");
    if (options_.max_step_s > 0.0) Check(IDASetMaxStep(ida.Get(), options_.max_step_s), "IDASetMaxStep");
    // Never step past the last output: models need not be defined beyond it.
    Check(IDASetStopTime(ida.Get(), output_times.back()), "IDASetStopTime");

    if (system.HasAlgebraic()) {
      const sundials::Vector id = sundials::MakeSerialVector(n, context);
      const std::span<double> id_values = View(id.Get(), size);
      for (size_t i = 0; i < size; ++i) id_values[i] = system.IsAlgebraic(static_cast<int>(i)) ? 0.0 : 1.0;
      Check(IDASetId(ida.Get(), id.Get()), "IDASetId");  // IDA keeps a copy
      // Constraints are in stabilised index-2 (GGL) form: keep the multipliers out of the error test.
      Check(IDASetSuppressAlg(ida.Get(), SUNTRUE), "IDASetSuppressAlg");
    }
  } catch (const sundials::SundialsError& e) {
    return finish(TerminationReason::kSetupFailure, std::string("set-up failed: ") + e.what());
  }

  if (system.HasAlgebraic() && options_.compute_initial_conditions) {
    // Algebraic y and differential y' from the differential y, so that F(t0, y0, y'0) = 0.
    const int flag = IDACalcIC(ida.Get(), IDA_YA_YDP_INIT, output_times.front());
    if (flag < 0 && data.stop != TerminationReason::kSuccess) return finish(data.stop, StopMessage(data.stop, t0));
    if (flag < 0) {
      std::string what = "IDACalcIC returned " + FlagName(flag) + " at t = " + FormatDouble(t0) + " s";
      if (const std::string cause = LikelyCause(flag, ida.Get(), system, context); !cause.empty())
        what += "; likely cause: " + cause;
      return finish(TerminationReason::kSetupFailure, what);
    }
    if (const int get = IDAGetConsistentIC(ida.Get(), y.Get(), yp.Get()); get < 0)
      return finish(TerminationReason::kSetupFailure, "IDAGetConsistentIC returned " + FlagName(get));
  }

  if (!observer(t0, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
    return finish(TerminationReason::kStoppedByObserver, "stopped by the observer at t = " + FormatDouble(t0) + " s");

  for (const double t_out : output_times) {
    // Also between outputs: IDA may reach t_out by interpolation, with no residual call.
    if (StopRequested(data)) return finish(data.stop, StopMessage(data.stop, summary.t_reached_s));
    // max_steps is a budget for the whole run, IDA's limit is per IDASolve call.
    long steps_taken = 0;
    IDAGetNumSteps(ida.Get(), &steps_taken);
    const long remaining = options_.max_steps - steps_taken;
    if (remaining <= 0)  // IDASetMaxNumSteps(0) would restore IDA's default of 500
      return finish(TerminationReason::kTooMuchWork, "the budget of " + std::to_string(options_.max_steps) +
                                                         " steps was used up at t = " +
                                                         FormatDouble(summary.t_reached_s) + " s");
    IDASetMaxNumSteps(ida.Get(), remaining);

    sunrealtype t_returned = summary.t_reached_s;
    const int flag = IDASolve(ida.Get(), t_out, &t_returned, y.Get(), yp.Get(), IDA_NORMAL);
    summary.t_reached_s = t_returned;
    if (flag < 0 && data.stop != TerminationReason::kSuccess) return finish(data.stop, StopMessage(data.stop, t_returned));
    if (flag < 0) {
      std::string what = "IDASolve returned " + FlagName(flag) + " at t = " + FormatDouble(t_returned) + " s";
      if (flag == IDA_TOO_MUCH_WORK) what += " after using the budget of " + std::to_string(options_.max_steps) + " steps";
      if (const std::string cause = LikelyCause(flag, ida.Get(), system, context); !cause.empty())
        what += "; likely cause: " + cause;
      return finish(ReasonFor(flag), what);
    }
    if (!observer(t_returned, ConstView(y.Get(), size), ConstView(yp.Get(), size)))
      return finish(TerminationReason::kStoppedByObserver,
                    "stopped by the observer at t = " + FormatDouble(t_returned) + " s");
  }
  return finish(TerminationReason::kSuccess, "reached t = " + FormatDouble(summary.t_reached_s) + " s");
}

}  // namespace shotdyn
