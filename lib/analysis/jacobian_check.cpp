#include "lib/analysis/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace shotdyn {

JacobianCheck CheckJacobian(const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& f,
                            const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic, double tol, double rel_step) {
  JacobianCheck check;
  Eigen::VectorXd fp, fm;
  f(x, fp);
  const auto m = fp.size(), n = x.size();
  if (analytic.rows() != m || analytic.cols() != n) {
    std::ostringstream s;
    s << "Jacobian is " << analytic.rows() << "x" << analytic.cols() << ", expected " << m << "x" << n;
    check.message = s.str();
    return check;
  }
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
  check.scale = std::max(fd.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index wi = 0, wj = 0;
  check.worst_difference = (analytic - fd).cwiseAbs().maxCoeff(&wi, &wj);
  check.ok = check.worst_difference <= tol * check.scale;
  if (check.ok) return check;
  std::ostringstream s;
  s << "worst entry (" << wi << ", " << wj << "): analytic " << analytic(wi, wj) << ", finite difference "
    << fd(wi, wj) << ", difference " << check.worst_difference << " > " << tol << " x scale " << check.scale;
  check.message = s.str();
  return check;
}

}  // namespace shotdyn
