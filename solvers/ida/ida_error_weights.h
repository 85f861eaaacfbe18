#pragma once
// IDA's error weights in one pass over the state (issue 17). Private to solvers/ida.
//
// With IDASVtolerances IDA sets w_i = 1/(rtol |y_i| + atol_i) before every step as N_VAbs,
// N_VLinearSum (the serial vector's VLin1: (rtol·|y_i|) + atol_i), N_VMin (only when some
// atol_i = 0) and N_VInv (1/x_i): three or four passes over y, ≈ 3 % of a 1600-element run.
// ErrorWeights does the same operations on each component in one loop and is handed to IDA
// as its weight function (IDAWFtolerances), so the weights are bitwise IDA's: a product, a
// sum and a division, each rounded once (a build for baseline x86-64 has no FMA to contract
// the product and the sum into; tests/models/ida_error_weights_test.cpp compares the bits).

#include <nvector/nvector_serial.h>

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace shotdyn {

class ErrorWeights {
 public:
  ErrorWeights(double rtol, std::span<const double> atol) : rtol_(rtol), atol_(atol.begin(), atol.end()) {
    for (const double a : atol_) some_atol_zero_ = some_atol_zero_ || !(a > 0.0);
  }

  /// w = 1/(rtol |y| + atol), component by component (y and w of atol's size). False if some
  /// rtol |y_i| + atol_i ≤ 0, where IDA's own fails too: with rtol ≥ 0 and atol ≥ 0 (which
  /// IDASVtolerances demands) a denominator can only reach 0 where atol_i = 0, and only then
  /// IDA checks (N_VMin ≤ 0, when some atol_i = 0); so do we, in a second pass that the first,
  /// dividing, pass does not pay for. A NaN y_i gives a NaN weight and passes, as in IDA.
  [[nodiscard]] bool Compute(std::span<const double> y, std::span<double> w) const noexcept {
    const double rtol = rtol_;
    const double* __restrict a = atol_.data();
    const double* __restrict yy = y.data();
    double* __restrict ww = w.data();
    const size_t n = atol_.size();
    for (size_t i = 0; i < n; ++i) ww[i] = 1.0 / (rtol * std::abs(yy[i]) + a[i]);
    if (!some_atol_zero_) return true;  // rtol ≥ 0: every denominator ≥ atol_i > 0 (or NaN)
    for (size_t i = 0; i < n; ++i)
      if (rtol * std::abs(yy[i]) + a[i] <= 0.0) return false;
    return true;
  }

  /// IDA's weight function (IDAEwtFn) on serial vectors, `self` an ErrorWeights: 0, or −1 for a
  /// non-positive denominator (IDA then returns IDA_ILL_INPUT, as with its own weights).
  static int Callback(N_Vector y, N_Vector w, void* self) noexcept {
    const auto& weights = *static_cast<const ErrorWeights*>(self);
    const size_t n = weights.atol_.size();
    return weights.Compute({N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(w), n}) ? 0 : -1;
  }

 private:
  double rtol_;
  std::vector<double> atol_;
  bool some_atol_zero_ = false;  // then check the denominators, as IDA does (its atolmin0)
};

}  // namespace shotdyn
