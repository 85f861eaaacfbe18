#pragma once
// Test tool: compares an analytic Jacobian with central finite differences
// (Ceres GradientChecker style). Returns an AssertionResult naming the worst entry.

#include <cmath>
#include <functional>
#include <sstream>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace shotdyn::testing {

/// f: R^n → R^m evaluated into `out`. Step h_j = rel_step · max(|x_j|, 1).
/// Passes when |J_a − J_fd| ≤ tol · (max|J_fd| over the matrix) entry by entry, so the
/// tolerance is relative to the Jacobian's scale (a sparse block has many exact zeros).
inline ::testing::AssertionResult CheckJacobian(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    const Eigen::MatrixXd& analytic, double tol, double rel_step = 1e-6) {
  Eigen::VectorXd fp, fm;
  f(x, fp);
  const auto m = fp.size(), n = x.size();
  if (analytic.rows() != m || analytic.cols() != n)
    return ::testing::AssertionFailure() << "Jacobian is " << analytic.rows() << "x" << analytic.cols()
                                         << ", expected " << m << "x" << n;
  Eigen::MatrixXd fd(m, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = rel_step * std::max(std::abs(x(j)), 1.0);
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    f(xp, fp);
    f(xm, fm);
    fd.col(j) = (fp - fm) / (2.0 * h);
  }
  const double scale = std::max(fd.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index wi = 0, wj = 0;
  const double worst = (analytic - fd).cwiseAbs().maxCoeff(&wi, &wj);
  if (worst <= tol * scale) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s << "worst entry (" << wi << ", " << wj << "): analytic " << analytic(wi, wj) << ", finite difference "
    << fd(wi, wj) << ", difference " << worst << " > " << tol << " x scale " << scale;
  return ::testing::AssertionFailure() << s.str();
}

}  // namespace shotdyn::testing
