// SolverOptions helpers (lib/solve/solver.h).

#include <gtest/gtest.h>

#include "lib/solve/solver.h"

namespace shotdyn {
namespace {

TEST(WithRtol, SetsRtolAndScalesEveryAbsoluteToleranceByTheSameFactor) {
  SolverOptions o;
  o.rtol = 1e-5;
  o.atol_position_m = 2e-8;
  o.atol_velocity_m_s = 3e-4;
  o.atol_orientation = 4e-9;
  o.atol_angular_velocity_rad_s = 5e-2;
  o.max_order = 5;
  const SolverOptions t = WithRtol(o, 1e-8);  // 1000x tighter
  EXPECT_DOUBLE_EQ(t.rtol, 1e-8);
  EXPECT_DOUBLE_EQ(t.atol_position_m, 2e-11);
  EXPECT_DOUBLE_EQ(t.atol_velocity_m_s, 3e-7);
  EXPECT_DOUBLE_EQ(t.atol_orientation, 4e-12);
  EXPECT_DOUBLE_EQ(t.atol_angular_velocity_rad_s, 5e-5);
  EXPECT_EQ(t.max_order, 5) << "everything else is kept";
  EXPECT_DOUBLE_EQ(o.rtol, 1e-5) << "the argument is not changed";
}

}  // namespace
}  // namespace shotdyn
