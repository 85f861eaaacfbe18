#pragma once
// Move-only owners of the SUNDIALS C handles every SUNDIALS-based solver uses (context,
// vectors, matrices, linear solvers). The integrator memory blocks (IDA, CVODE, ERKStep)
// get their owners in their solver's .cpp, from UniqueHandle.
// Private to solvers/: no header outside it includes this one.
//
// The factory functions throw SundialsError when SUNDIALS cannot create the
// object; the solver turns that into TerminationReason::kSetupFailure.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace shotdyn::sundials {

/// A SUNDIALS call failed while the integrator was being set up.
class SundialsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Owns one pointer-like C handle and releases it with Deleter. Move-only.
template <typename Handle, typename Deleter>
class UniqueHandle {
 public:
  UniqueHandle() = default;
  explicit UniqueHandle(Handle handle) noexcept : handle_(handle) {}
  ~UniqueHandle() { Reset(); }

  UniqueHandle(const UniqueHandle&) = delete;
  UniqueHandle& operator=(const UniqueHandle&) = delete;
  UniqueHandle(UniqueHandle&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  UniqueHandle& operator=(UniqueHandle&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }

  [[nodiscard]] Handle Get() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ != nullptr; }
  void Reset() noexcept {
    if (handle_ != nullptr) Deleter{}(handle_);
    handle_ = nullptr;
  }

 private:
  Handle handle_ = nullptr;
};

struct ContextDeleter {
  void operator()(SUNContext context) const noexcept { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector vector) const noexcept { N_VDestroy(vector); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix matrix) const noexcept { SUNMatDestroy(matrix); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver solver) const noexcept { SUNLinSolFree(solver); }
};

using Context = UniqueHandle<SUNContext, ContextDeleter>;
using Vector = UniqueHandle<N_Vector, VectorDeleter>;
using Matrix = UniqueHandle<SUNMatrix, MatrixDeleter>;
using LinearSolver = UniqueHandle<SUNLinearSolver, LinearSolverDeleter>;

/// Throws SundialsError naming `call` unless `flag` is 0 (SUNDIALS' success).
inline void Check(int flag, const char* call) {
  if (flag != 0) throw SundialsError(std::string(call) + " failed with flag " + std::to_string(flag));
}

template <typename Owner>
Owner CheckCreated(Owner owner, const char* call) {
  if (!owner) throw SundialsError(std::string(call) + " returned NULL");
  return owner;
}

inline Context MakeContext() {
  SUNContext context = nullptr;
  // SUNDIALS 6.x takes a void* communicator (NULL for serial); 7.x's SUN_COMM_NULL does not exist.
  Check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  return CheckCreated(Context(context), "SUNContext_Create");
}

inline Vector MakeSerialVector(sunindextype length, const Context& context) {
  return CheckCreated(Vector(N_VNew_Serial(length, context.Get())), "N_VNew_Serial");
}

}  // namespace shotdyn::sundials
