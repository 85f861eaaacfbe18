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
  ErrorWeights(double rtol, std::span<const double> atol) : rtol_(rtol), atol_(atol.begin(), atol.end()) {}

  /// w = 1/(rtol |y| + atol), component by component (y and w of atol's size). False if some
  /// rtol |y_i| + atol_i ≤ 0, where IDA's own would fail too: a denominator can only reach 0
  /// with atol_i = 0 (IDASVtolerances refuses atol_i < 0), and then IDA checks (N_VMin ≤ 0).
  /// A NaN y_i gives a NaN weight, as IDA's (its check compares, and NaN compares false).
  [[nodiscard]] bool Compute(std::span<const double> y, std::span<double> w) const noexcept {
    const double* a = atol_.data();
    const size_t n = atol_.size();
    bool positive = true;
    for (size_t i = 0; i < n; ++i) {
      const double d = rtol_ * std::abs(y[i]) + a[i];
      positive &= !(d <= 0.0);
      w[i] = 1.0 / d;
    }
    return positive;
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
};

}  // namespace shotdyn
