#pragma once
// Analytic Jacobian against central finite differences (as Ceres' GradientChecker): for the
// authors of user loads (models/loads/load.h, autodiff_load.h) and for the library's own
// tests (tests/support/jacobian_check.h wraps it as a GoogleTest AssertionResult). Wrap a
// load's residual block as f(x) over the state entries it reads and compare its Jacobian.

#include <functional>
#include <string>

#include <Eigen/Core>

namespace shotdyn {

struct JacobianCheck {
  bool ok = false;
  std::string message;          ///< on failure: the worst entry, both values, the difference and the bound
  double worst_difference = 0;  ///< max |J_a − J_fd| over the matrix
  double scale = 0;             ///< max |J_fd| over the matrix (at least 1e-300)
};

/// f: Rⁿ → Rᵐ evaluated into `out`. Step h_j = rel_step · max(|x_j|, 1), central differences
/// (error O(h²) times the third derivative). Passes when |J_a − J_fd| ≤ tol · (max |J_fd|
/// over the matrix) entry by entry, so the tolerance is relative to the Jacobian's scale (a
/// sparse block has many exact zeros). A size mismatch fails with a message saying so.
[[nodiscard]] JacobianCheck CheckJacobian(const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& f,
                                          const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic, double tol,
                                          double rel_step = 1e-6);

}  // namespace shotdyn
