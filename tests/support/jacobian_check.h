#pragma once
// Test tool: the library's public Jacobian checker (lib/analysis/jacobian_check.h, analytic
// vs central finite differences) as a GoogleTest AssertionResult naming the worst entry.

#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "lib/analysis/jacobian_check.h"

namespace shotdyn::testing {

/// As shotdyn::CheckJacobian: passes when |J_a − J_fd| ≤ tol · (max|J_fd| over the matrix).
inline ::testing::AssertionResult CheckJacobian(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    const Eigen::MatrixXd& analytic, double tol, double rel_step = 1e-6) {
  const JacobianCheck check = shotdyn::CheckJacobian(f, x, analytic, tol, rel_step);
  if (check.ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << check.message;
}

}  // namespace shotdyn::testing
