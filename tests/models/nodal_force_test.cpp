// The constant nodal force and its optional space-fixed moment (models/loads/nodal_force.h):
// the moment stays fixed in G whatever the node's orientation, and its Jacobian with respect
// to the orientation is exact against finite differences.

#include "models/loads/nodal_force.h"

#include <random>

#include <gtest/gtest.h>

#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

NodeWrench<double> Eval(const Load& load, const NodeKinematics<double>& x) {
  NodeWrench<double> w;
  load.Evaluate(0.0, std::span(&x, 1), std::span(&w, 1));
  return w;
}

TEST(ConstantNodalForce, MomentIsFixedInSpaceAndItsJacobianExact) {
  const Vec3<double> f_G(1.0, -2.0, 3.0), m_G(0.2, -0.5, 0.7);
  const ConstantNodalForce load("test", 0, f_G, m_G);
  EXPECT_FALSE(load.ConstantInState());  // the moment in L depends on q
  EXPECT_TRUE(ConstantNodalForce("force only", 0, f_G).ConstantInState());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    // A non-unit quaternion too: the load must use q/|q|, as every other use does.
    const Quat<double> q = QuatFromRotationVector(Vec3<double>(2 * u(rng), u(rng), u(rng))) * (1 + 0.01 * u(rng));
    const NodeKinematics<double> x{Vec3<double>(u(rng), u(rng), u(rng)), Vec3<double>(u(rng), u(rng), u(rng)), q,
                                   Vec3<double>(100 * u(rng), u(rng), u(rng))};
    const NodeWrench<double> w = Eval(load, x);
    EXPECT_LT((w.f_G - f_G).norm(), 1e-15);
    // R m_L = M_G: the node's moment expressed back in G is the given one (rounding only).
    EXPECT_LT((QuatToMatrix<double>(q) * w.m_L - m_G).norm(), 1e-14);
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6, 13);
    load.Jacobian(0.0, std::span(&x, 1), jac);
    auto f = [&](const Eigen::VectorXd& s, Eigen::VectorXd& out) {
      const NodeKinematics<double> xs{s.segment<3>(0), s.segment<3>(3), s.segment<4>(6), s.segment<3>(10)};
      const NodeWrench<double> ws = Eval(load, xs);
      out.resize(6);
      out << ws.f_G, ws.m_L;
    };
    Eigen::VectorXd packed(13);
    packed << x.p_GN_G, x.v_GN_G, x.q_GL, x.w_GN_L;
    // m_L is smooth (quadratic over |q|²) in q: central differences at a 1e-7 step are good
    // to ~1e-9 of the Jacobian's scale; 1e-6 leaves room.
    EXPECT_TRUE(testing::CheckJacobian(f, packed, jac, 1e-6, 1e-7));
    EXPECT_GT(jac.block(3, 6, 3, 4).cwiseAbs().maxCoeff(), 0.1);  // the q columns carry the moment
  }
}

}  // namespace
}  // namespace shotdyn
