#include "models/loads/load.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shotdyn {
namespace {

double& Component(NodeKinematics<double>& x, int k) {
  if (k < 3) return x.p_GN_G(k);
  if (k < 6) return x.v_GN_G(k - 3);
  if (k < 10) return x.q_GL(k - 6);
  return x.w_GN_L(k - 10);
}

}  // namespace

void Load::Jacobian(double t, std::span<const NodeKinematics<double>> x, Eigen::Ref<Eigen::MatrixXd> jac) const {
  // Central differences with step 1e-6 relative (≥ 1e-6 absolute): the truncation error
  // (h² f''') and the round-off (ε f / h) balance near h ~ 1e-5..1e-6 for smooth loads.
  const size_t k_nodes = x.size();
  std::vector<NodeKinematics<double>> xp(x.begin(), x.end());
  std::vector<NodeWrench<double>> fp(k_nodes), fm(k_nodes);
  for (size_t n = 0; n < k_nodes; ++n)
    for (int k = 0; k < kLoadStateSize; ++k) {
      double& c = Component(xp[n], k);
      const double c0 = c, h = 1e-6 * std::max(1.0, std::abs(c0));
      c = c0 + h;
      Evaluate(t, xp, fp);
      c = c0 - h;
      Evaluate(t, xp, fm);
      c = c0;
      const Eigen::Index col = static_cast<Eigen::Index>(n) * kLoadStateSize + k;
      for (size_t i = 0; i < k_nodes; ++i) {
        const Eigen::Index row = static_cast<Eigen::Index>(i) * 6;
        jac.block<3, 1>(row, col) = (fp[i].f_G - fm[i].f_G) / (2.0 * h);
        jac.block<3, 1>(row + 3, col) = (fp[i].m_L - fm[i].m_L) / (2.0 * h);
      }
    }
}

}  // namespace shotdyn
