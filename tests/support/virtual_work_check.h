#pragma once
// A check shared by the tests of every kernel that puts a force at a point between two nodes
// (material points, moving stations): the nodal wrenches `out` must be statically equivalent
// to the force f and moment m at the point and do the same work. That is, the resultant is f,
// the moment about the origin is r × f + m, and Σ f_k·v_k + m_k·ω_k = f·v + m·ω, with the
// point's position r_G, velocity v_G and angular velocity w_G.

#include <array>

#include <gtest/gtest.h>

#include "models/loads/load.h"

namespace shotdyn::testing {

inline void ExpectVirtualWorkSplit(const std::array<NodeWrench<double>, 2>& out,
                                   const std::array<NodeKinematics<double>, 2>& x, const Vec3<double>& f,
                                   const Vec3<double>& m, const Vec3<double>& r_G, const Vec3<double>& v_G,
                                   const Vec3<double>& w_G) {
  Vec3<double> resultant = Vec3<double>::Zero(), moment = Vec3<double>::Zero();
  double power = 0.0;
  for (size_t k = 0; k < 2; ++k) {
    const Mat3<double> r = QuatToMatrix<double>(x[k].q_GL);
    resultant += out[k].f_G;
    moment += x[k].p_GN_G.cross(out[k].f_G) + r * out[k].m_L;
    power += out[k].f_G.dot(x[k].v_GN_G) + out[k].m_L.dot(x[k].w_GN_L);
  }
  // Identities of the virtual-work split: the round-off of ~1e4 N forces (1e-16 relative,
  // a few hundred operations) is far below 1e-9 of the scales f, |r × f| and f·v.
  EXPECT_LT((resultant - f).norm(), 1e-9 * f.norm());
  EXPECT_LT((moment - (r_G.cross(f) + m)).norm(), 1e-9 * (f.norm() + m.norm()));
  EXPECT_NEAR(power, f.dot(v_G) + m.dot(w_G), 1e-9 * (f.norm() * v_G.norm() + m.norm() * w_G.norm()));
}

}  // namespace shotdyn::testing
