// The assembled shot model: sizes and pattern, zero residual in the stress-free
// state at rest, the assembled Jacobian against finite differences (with pins
// as constraints and as penalties, a spin drive and every damping term on),
// and mass/inertia lumping against the geometry.

#include "models/shot/shot_model.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "models/shot/diagnostics.h"
#include "support/case_builders.h"
#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

using shotdyn::testing::NodeAt;
using shotdyn::testing::Pin;
using shotdyn::testing::RodCase;

Eigen::MatrixXd Dense(const CscPattern& p, std::span<const double> values) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(p.Rows(), p.Cols());
  for (CscPattern::Index c = 0; c < p.Cols(); ++c)
    for (auto k = p.ColumnPointers()[static_cast<size_t>(c)]; k < p.ColumnPointers()[static_cast<size_t>(c) + 1]; ++k)
      m(p.RowIndices()[static_cast<size_t>(k)], c) += values[static_cast<size_t>(k)];
  return m;
}

TEST(ShotModel, SizesAndLumpedMass) {
  CaseSpec c = RodCase(10);
  c.pins.push_back(Pin(0, PinSpec::Mode::kPoint, PinSpec::Method::kConstraint));
  c.pins.push_back(Pin(10, PinSpec::Mode::kAxis, PinSpec::Method::kConstraint));
  const ShotModel m(c);
  EXPECT_EQ(m.NodeCount(), 11);
  EXPECT_EQ(m.Size(), 11 * 13 + 2 * (3 + 2));  // two multipliers per held component
  const double area = std::numbers::pi * 0.25 * 0.01 * 0.01;
  EXPECT_NEAR(m.TotalMass_kg(), 7850 * area * 1.0, 1e-12);  // lumping conserves mass exactly
  double polar = 0.0;
  for (int n = 0; n < m.NodeCount(); ++n) polar += m.Node(n).inertia_L_kg_m2(0);
  EXPECT_NEAR(polar, 7850 * area * 1.0 * 0.005 * 0.005 / 2.0, 1e-15);  // ½ m r² of the rod
}

TEST(ShotModel, StressFreeBowedRodAtRestHasZeroResidual) {
  const CaseSpec c = RodCase(8, 1.0, 0.01, 1e-3);
  const ShotModel m(c);
  std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size()), r(y.size());
  m.InitialState(0.0, y, yp);
  ASSERT_EQ(m.Residual(0.0, y, yp, r), EvalStatus::kOk);
  double worst = 0.0;
  for (double v : r) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-6);  // forces of ~EA × 1e-16 m of rounding; EA ≈ 1.6e7 N
  for (double v : yp) EXPECT_LT(std::abs(v), 1e-3);
}

struct JacobianCase {
  const char* name;
  PinSpec::Method method;
  bool drive;
  bool damping;
  double gyro_factor = 1.0;  // RunSpec::test_only_gyroscopic_factor: the variant keeps an exact Jacobian
};

class AssembledJacobian : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(AssembledJacobian, MatchesFiniteDifferences) {
  const JacobianCase jc = GetParam();
  CaseSpec c = RodCase(4, 0.4, 0.01, 2e-3);
  c.pins.push_back(Pin(0, PinSpec::Mode::kPoint, jc.method));
  c.pins.push_back(Pin(4, PinSpec::Mode::kAxis, jc.method));
  if (jc.drive) {
    SpinDriveSpec d;
    d.at = NodeAt(0);
    d.spin_rate_rad_s = 1000.0;  // equal to the initial spin, as the model requires
    c.drives.push_back(d);
  }
  if (jc.damping) {
    c.parts[0].damping = {3.0, 2.0, 1e-4};
  }
  c.initial.spin_rate_rad_s = 1000.0;  // large enough that gyroscopic entries (I ω ~ 1e-3) stand out
  c.run.test_only_gyroscopic_factor = jc.gyro_factor;
  const ShotModel m(c);
  std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size());
  m.InitialState(0.0, y, yp);
  // Move away from the reference so that every term is active.
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < m.Size(); ++i) {
    const auto kind = m.Kinds()[static_cast<size_t>(i)];
    const double scale = kind == ComponentKind::kPosition ? 1e-4
                         : kind == ComponentKind::kOrientation ? 1e-3
                         : kind == ComponentKind::kMultiplier ? 10.0 : 1.0;
    y[static_cast<size_t>(i)] += scale * n(rng);
    yp[static_cast<size_t>(i)] += scale * n(rng);
  }
  const auto nnz = static_cast<size_t>(m.JacobianPattern().NonZeros());
  std::vector<double> j0(nnz), j1(nnz);
  ASSERT_EQ(m.Jacobian(0.1, y, yp, 0.0, j0), EvalStatus::kOk);
  ASSERT_EQ(m.Jacobian(0.1, y, yp, 1.0, j1), EvalStatus::kOk);
  const Eigen::MatrixXd dfdy = Dense(m.JacobianPattern(), j0);
  const Eigen::MatrixXd dfdyp = Dense(m.JacobianPattern(), j1) - dfdy;
  const Eigen::VectorXd y_vec = Eigen::Map<const Eigen::VectorXd>(y.data(), m.Size());
  const Eigen::VectorXd yp_vec = Eigen::Map<const Eigen::VectorXd>(yp.data(), m.Size());
  auto res_y = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out.resize(m.Size());
    (void)m.Residual(0.1, std::span<const double>(x.data(), static_cast<size_t>(x.size())), yp,
                     std::span<double>(out.data(), static_cast<size_t>(out.size())));
  };
  auto res_yp = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out.resize(m.Size());
    (void)m.Residual(0.1, y, std::span<const double>(x.data(), static_cast<size_t>(x.size())),
                     std::span<double>(out.data(), static_cast<size_t>(out.size())));
  };
  // Relative to the largest entry (the penalty or axial stiffness, ~1e8): central
  // differences are good to ~1e-8 of it; a missing gyroscopic, Ξ or drive term
  // is larger than 1e-7 of the scale, so this still catches it.
  EXPECT_TRUE(shotdyn::testing::CheckJacobian(res_y, y_vec, dfdy, 1e-7, 1e-7));
  // F is linear in y', so a unit step is exact; only rounding of the ~1e4 N residual remains.
  EXPECT_TRUE(shotdyn::testing::CheckJacobian(res_yp, yp_vec, dfdyp, 1e-9, 1.0));

  // Entry-wise check on the small (rotational) rows, whose scale is far below the axial one.
  Eigen::VectorXd r0;
  res_y(y_vec, r0);
  for (int node = 0; node < m.NodeCount(); ++node)
    for (int k = 0; k < 3; ++k) {
      const int row = 13 * node + 10 + k;
      for (int col = 0; col < m.Size(); ++col) {
        Eigen::VectorXd xp = y_vec, xm = y_vec, rp, rm;
        const double h = 1e-7 * std::max(1.0, std::abs(y_vec(col)));
        xp(col) += h;
        xm(col) -= h;
        res_y(xp, rp);
        res_y(xm, rm);
        const double fd = (rp(row) - rm(row)) / (2 * h);
        // Relative to the entry itself (1e-5: FD truncation is ~h² ≈ 1e-14 relative, rounding
        // ~1e-16·|r|/h ≈ 1e-8 absolute), plus a floor of 1e-8 of the row's largest (elastic) entry.
        const double row_scale = dfdy.row(row).cwiseAbs().maxCoeff();
        EXPECT_NEAR(dfdy(row, col), fd, 1e-5 * std::abs(fd) + 1e-8 * row_scale)
            << "row " << m.ComponentName(row) << " col " << m.ComponentName(col);
      }
    }
}

INSTANTIATE_TEST_SUITE_P(Supports, AssembledJacobian,
                         ::testing::Values(JacobianCase{"constraint", PinSpec::Method::kConstraint, false, false},
                                           JacobianCase{"penalty", PinSpec::Method::kPenalty, false, false},
                                           JacobianCase{"drive", PinSpec::Method::kConstraint, true, false},
                                           JacobianCase{"damped", PinSpec::Method::kPenalty, true, true},
                                           JacobianCase{"gyro_flipped_test_only", PinSpec::Method::kPenalty, false, false, -1.0}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(ShotModel, InvariantsOfRigidSpin) {
  CaseSpec c = RodCase(10);
  c.initial.spin_rate_rad_s = 50.0;
  const ShotModel m(c);
  std::vector<double> y(static_cast<size_t>(m.Size())), yp(y.size());
  m.InitialState(0.0, y, yp);
  const ShotInvariants inv = ComputeInvariants(m, y);
  const double polar = m.TotalMass_kg() * 0.005 * 0.005 / 2.0;
  EXPECT_NEAR(inv.angular_momentum_G(0), polar * 50.0, 1e-12 * polar * 50.0);
  EXPECT_NEAR(inv.kinetic_energy_j, 0.5 * polar * 2500.0, 1e-12);
  EXPECT_NEAR(NodeSpinRate(y, 5), 50.0, 1e-12);
}

}  // namespace
}  // namespace shotdyn

namespace shotdyn {
namespace {

TEST(ShotModel, RejectsAnAxisPinOffTheAxis) {
  CaseSpec c = shotdyn::testing::RodCase(10, 1.0, 0.01, 1e-3);
  c.pins.push_back(shotdyn::testing::Pin(5, PinSpec::Mode::kAxis, PinSpec::Method::kConstraint));  // mid-span: 1 mm off
  try {
    const ShotModel m(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rod.node[5]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("off the bore axis"), std::string::npos) << e.what();
  }
}

TEST(ShotModel, RejectsADriveInconsistentWithTheInitialSpin) {
  CaseSpec c = shotdyn::testing::RodCase(4);
  SpinDriveSpec d;
  d.at = shotdyn::testing::NodeAt(0);
  d.spin_rate_rad_s = 100.0;
  c.drives.push_back(d);
  c.initial.spin_rate_rad_s = 90.0;
  EXPECT_THROW(ShotModel{c}, std::invalid_argument);
  c.initial.spin_rate_rad_s = 100.0;
  EXPECT_NO_THROW(ShotModel{c});
}

TEST(ShotModel, SpinReferenceDefaultsToTheDrivenNodeAndTakesAStation) {
  CaseSpec c = shotdyn::testing::RodCase(10);
  SpinDriveSpec d;
  d.at = shotdyn::testing::NodeAt(9);
  c.drives.push_back(d);
  c.run.spin_reference_part = "rod";
  EXPECT_EQ(ShotModel{c}.SpinReferenceNode(), 9);
  // By station: the nearest node of the mesh as built (one rule with every other reference).
  c.run.spin_reference_x_m = 0.42;
  EXPECT_EQ(ShotModel{c}.SpinReferenceNode(), 4);
}

}  // namespace
}  // namespace shotdyn

namespace shotdyn {
namespace {

// Gravity and a distributed axial force through the assembled model: the residual's
// velocity rows of a rod at rest in its stress-free state hold −(the external forces), so
// their sums are −M g and −f' L exactly (tributary lengths add up to the part's length).
TEST(ShotModelLoads, GravityAndDistributedForceSumToTheirTotals) {
  CaseSpec c = testing::RodCase(7, 0.7, 0.02);
  c.gravity = {0.0, -9.81, 0.5};
  DistributedForceSpec d;
  d.part = "rod";
  d.force_per_length_n_m = 1e4;
  d.table_t_s = {0.0, 1.0};
  d.table_scale = {0.0, 2.0};
  c.distributed_forces.push_back(d);
  const ShotModel model(c);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size()), r(y.size());
  model.InitialState(0.0, y, yp);
  std::fill(yp.begin(), yp.end(), 0.0);
  ASSERT_EQ(model.Residual(0.5, y, yp, r), EvalStatus::kOk);
  Vec3<double> sum = Vec3<double>::Zero();
  for (int n = 0; n < model.NodeCount(); ++n)
    for (int k = 0; k < 3; ++k) sum(k) -= r[static_cast<size_t>(kNodeStateSize * n + node_offset::kVelocity + k)];
  const double m = model.TotalMass_kg();
  // At t = 0.5 the table scales the force by 1: f' L = 1e4 · 0.7 = 7000 N along x_G.
  EXPECT_NEAR(sum(0), 7000.0, 1e-9 * 7000.0);
  EXPECT_NEAR(sum(1), -9.81 * m, 1e-12 * 9.81 * m);
  EXPECT_NEAR(sum(2), 0.5 * m, 1e-12 * m);
}

}  // namespace
}  // namespace shotdyn
