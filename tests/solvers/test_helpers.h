#pragma once
// Test tools for the solver tests: an independent Jacobian check, an elliptic-integral
// reference, and a recorder for the observer's output.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/solve/solver.h"

namespace shotdyn::test {

/// Complete elliptic integral of the first kind K(k) = ∫₀^{π/2} dφ / √(1 − k² sin²φ),
/// by Gauss' arithmetic–geometric mean: K(k) = π / (2 AGM(1, √(1 − k²))).
inline double EllipticK(double k) {
  double a = 1.0;
  double b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 60 && std::abs(a - b) > 1e-16 * a; ++i) {
    const double next_a = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = next_a;
  }
  return std::numbers::pi / (2.0 * a);
}

/// Compares DaeSystem::Jacobian with central differences of DaeSystem::Residual in
/// y and y' (J = ∂F/∂y + cj ∂F/∂y'), on and off the pattern (off-pattern derivatives must vanish).
inline ::testing::AssertionResult JacobianMatchesDifferences(const DaeSystem& system, double t,
                                                             std::vector<double> y, std::vector<double> yp,
                                                             double cj, double tolerance) {
  const int n = system.Size();
  const auto size = static_cast<size_t>(n);
  const CscPattern& pattern = system.JacobianPattern();
  std::vector<double> values(static_cast<size_t>(pattern.NonZeros()));
  if (system.Jacobian(t, y, yp, cj, values) != EvalStatus::kOk) return ::testing::AssertionFailure() << "Jacobian failed";
  std::vector<double> r_plus(size), r_minus(size);
  for (int j = 0; j < n; ++j) {
    const auto col = static_cast<size_t>(j);
    std::vector<double> column(size, 0.0);
    for (auto* v : {&y, &yp}) {
      const double scale = (v == &y) ? 1.0 : cj;
      const double h = 1e-6 * std::max(1.0, std::abs((*v)[col]));
      const double saved = (*v)[col];
      (*v)[col] = saved + h;
      (void)system.Residual(t, y, yp, r_plus);
      (*v)[col] = saved - h;
      (void)system.Residual(t, y, yp, r_minus);
      (*v)[col] = saved;
      for (size_t i = 0; i < size; ++i) column[i] += scale * (r_plus[i] - r_minus[i]) / (2.0 * h);
    }
    for (int i = 0; i < n; ++i) {
      const auto k = pattern.Find(i, j);
      const double analytic = k < 0 ? 0.0 : values[static_cast<size_t>(k)];
      const double numeric = column[static_cast<size_t>(i)];
      if (std::abs(analytic - numeric) > tolerance * std::max(1.0, std::abs(numeric)))
        return ::testing::AssertionFailure() << "J(" << i << ", " << j << ") = " << analytic
                                             << (k < 0 ? " (not in pattern)" : "") << ", differences give " << numeric;
    }
  }
  return ::testing::AssertionSuccess();
}

/// Everything the observer saw.
struct Trajectory {
  std::vector<double> t;
  std::vector<std::vector<double>> y;
  std::vector<std::vector<double>> yp;
  OutputObserver Observer() {
    return [this](double time, std::span<const double> values, std::span<const double> rates) {
      t.push_back(time);
      y.emplace_back(values.begin(), values.end());
      yp.emplace_back(rates.begin(), rates.end());
      return true;
    };
  }
};

/// n equally spaced times in (t0, t1].
inline std::vector<double> OutputTimes(double t0, double t1, int n) {
  std::vector<double> times;
  for (int i = 1; i <= n; ++i) times.push_back(t0 + (t1 - t0) * i / n);
  return times;
}

inline SolverSummary Integrate(Solver& solver, const DaeSystem& system, std::span<const double> times, Trajectory& out,
                         double t0 = 0.0) {
  std::vector<double> y0(static_cast<size_t>(system.Size())), yp0(y0.size());
  system.InitialState(t0, y0, yp0);
  return solver.Solve(system, t0, y0, yp0, times, out.Observer());
}

/// gtest parameter name for a solver name: "ida-klu" → "ida_klu".
inline std::string Identifier(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}
inline std::string SolverParamName(const ::testing::TestParamInfo<std::string>& param_info) {
  return Identifier(param_info.param);
}

}  // namespace shotdyn::test
