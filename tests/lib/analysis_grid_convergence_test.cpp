// Grid convergence analysis (lib/analysis/grid_convergence.h) against sequences whose
// order, limit and GCI are known by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lib/analysis/grid_convergence.h"

namespace shotdyn {
namespace {

// f(h) sampled at the given sizes, finest first.
template <typename F>
std::vector<double> Sample(F f, const std::vector<double>& h) {
  std::vector<double> v;
  for (double x : h) v.push_back(f(x));
  return v;
}

TEST(GridConvergence, SecondOrderSequenceGivesOrderTwoAndTheExactLimit) {
  // f = 1 + 0.1 h²: 1.1, 1.4, 2.6 at h = 1, 2, 4; e21 = 0.3, e32 = 1.2, so p = ln 4 / ln 2 = 2,
  // f_ext = 1.1 − 0.3 / 3 = 1, GCI = 1.25 · (0.3 / 1.1) / 3 with the default scale |f1|.
  const std::vector<double> f = Sample([](double h) { return 1 + 0.1 * h * h; }, {1, 2, 4});
  const auto t = AnalyseGridConvergence(f, 2.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kMonotone);
  // 1e-12: the values carry only round-off (~1e-16) and p = ln(e32/e21)/ln 2 amplifies it by ~10.
  EXPECT_NEAR(t[0].order, 2.0, 1e-12);
  EXPECT_NEAR(t[0].richardson, 1.0, 1e-12);
  EXPECT_NEAR(t[0].gci_fine, 1.25 * (0.3 / 1.1) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(t[0].scale, 1.1);
  EXPECT_NEAR(t[0].e21, 0.3, 1e-15);
  EXPECT_NEAR(t[0].e32, 1.2, 1e-15);
}

TEST(GridConvergence, FirstOrderAtRatioThree) {
  // f = 5 − 2 h at h = 1, 3, 9: e21 = −4, e32 = −12, p = ln 3 / ln 3 = 1, f_ext = 3 − (−4)/(3 − 1) = 5.
  const auto t = AnalyseGridConvergence(Sample([](double h) { return 5 - 2 * h; }, {1, 3, 9}), 3.0);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kMonotone);
  EXPECT_NEAR(t[0].order, 1.0, 1e-12);  // round-off only, as above
  EXPECT_NEAR(t[0].richardson, 5.0, 1e-12);
}

TEST(GridConvergence, UnequalRatiosRecoverTheOrderOfAPowerLaw) {
  // f = 2 − 0.5 h^1.5 at h = 0.1, 0.13, 0.21 (r21 = 1.3, r32 ≈ 1.615): the equation
  // e32/e21 = r21^p (r32^p − 1)/(r21^p − 1) has the root p = 1.5 exactly, f_ext = 2.
  const std::vector<double> h = {0.1, 0.13, 0.21};
  const auto t = AnalyseGridConvergence(Sample([](double x) { return 2 - 0.5 * std::pow(x, 1.5); }, h), h);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kMonotone);
  EXPECT_NEAR(t[0].order, 1.5, 1e-9);       // bisection to 1e-15 relative; values' round-off amplified ~1e3
  EXPECT_NEAR(t[0].richardson, 2.0, 1e-10);
  EXPECT_NEAR(t[0].r21, 1.3, 1e-15);
}

TEST(GridConvergence, OscillatingSequenceIsFlaggedWithNoOrder) {
  const std::vector<double> f = {1.0, 1.1, 0.95};  // differences +0.1, −0.15: a sign change
  const auto t = AnalyseGridConvergence(f, 2.0);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kOscillatory);
  EXPECT_TRUE(std::isnan(t[0].order));
  EXPECT_TRUE(std::isnan(t[0].richardson));
  EXPECT_TRUE(std::isnan(t[0].gci_fine));
  EXPECT_STREQ(ToString(t[0].kind), "oscillatory");
}

TEST(GridConvergence, DifferencesGrowingOnRefinementAreDivergentWithNoOrder) {
  // Same signs, but the fine difference (0.2) larger than the coarse one (0.1): p would be −1.
  const auto t = AnalyseGridConvergence(std::vector<double>{1.0, 1.2, 1.3}, 2.0);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kDivergent);
  EXPECT_TRUE(std::isnan(t[0].order));
  // With unequal ratios the threshold is ln r32 / ln r21 (the limit p → 0), not 1: at
  // r21 = 2, r32 = 1.2 it is 0.263, so e32/e21 = 0.9 converges and e32/e21 = 0.2 does not.
  const std::vector<double> h = {1.0, 2.0, 2.4};
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{0.0, 1.0, 1.9}, h)[0].kind, ConvergenceKind::kMonotone);
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{0.0, 1.0, 1.2}, h)[0].kind, ConvergenceKind::kDivergent);
}

TEST(GridConvergence, FineDifferenceAtRoundOffIsConverged) {
  const double one = 1.0;
  const auto t = AnalyseGridConvergence(std::vector<double>{one, one + 4 * std::numeric_limits<double>::epsilon(), 1.2}, 2.0);
  EXPECT_EQ(t[0].kind, ConvergenceKind::kConverged);
  EXPECT_DOUBLE_EQ(t[0].gci_fine, 0.0);
  EXPECT_DOUBLE_EQ(t[0].richardson, 1.0);
  EXPECT_TRUE(std::isnan(t[0].order)) << "no order is invented for a converged triple";
  // All three equal: converged as well.
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{3.0, 3.0, 3.0}, 2.0)[0].kind, ConvergenceKind::kConverged);
  // A coarse pair that agrees while the fine one does not is not convergence.
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{1.0, 1.1, 1.1}, 2.0)[0].kind, ConvergenceKind::kDivergent);
}

TEST(GridConvergence, NoiseLevelFromTheCaller) {
  GridConvergenceOptions o;
  o.noise = 1e-8;
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{1.0, 1.0 + 5e-9, 1.1}, 2.0, o)[0].kind,
            ConvergenceKind::kConverged);
  o.noise = 1e-9;
  EXPECT_EQ(AnalyseGridConvergence(std::vector<double>{1.0, 1.0 + 5e-9, 1.1}, 2.0, o)[0].kind,
            ConvergenceKind::kMonotone);
}

TEST(GridConvergence, GciIsRelativeToTheScaleGiven) {
  // A near-zero quantity, f = 1e-4 + 0.01 h²: relative to |f1| its GCI would be huge;
  // relative to a scale of 1 it is 1.25 · |e21| / (2² − 1) with e21 = 0.01 · (4 − 1) · 0.25².
  const std::vector<double> f = Sample([](double h) { return 1e-4 + 0.01 * h * h; }, {0.25, 0.5, 1.0});
  GridConvergenceOptions o;
  o.scale = 1.0;
  const auto t = AnalyseGridConvergence(f, 2.0, o);
  const double e21 = 0.01 * 3 * 0.0625;
  EXPECT_NEAR(t[0].gci_fine, 1.25 * e21 / 3.0, 1e-14);
  EXPECT_DOUBLE_EQ(t[0].scale, 1.0);
  const auto relative_to_value = AnalyseGridConvergence(f, 2.0);
  EXPECT_GT(relative_to_value[0].gci_fine, 1.0) << "against |f1| = 7.25e-4 the same error is over 100 %";
}

TEST(GridConvergence, EveryConsecutiveTripleOfALongerSequence) {
  // Five meshes of f = h² + h³ (order 2 asymptotically): three triples, finest first. For
  // the triple whose finest size is h, e32/e21 = 4 (3 + 14h)/(3 + 7h), so its observed order
  // is 2 + log2((3 + 14h)/(3 + 7h)): above 2, approaching 2 as h shrinks.
  const std::vector<double> f = Sample([](double h) { return h * h + h * h * h; }, {1. / 16, 1. / 8, 1. / 4, 1. / 2, 1.});
  const auto t = AnalyseGridConvergence(f, 2.0);
  ASSERT_EQ(t.size(), 3u);
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(t[k].finest, k);
    EXPECT_EQ(t[k].kind, ConvergenceKind::kMonotone);
    EXPECT_GT(t[k].order, 2.0);
    const double h = std::pow(2.0, static_cast<double>(k)) / 16;
    EXPECT_NEAR(t[k].order, 2 + std::log2((3 + 14 * h) / (3 + 7 * h)), 1e-10);  // round-off amplified
    if (k > 0) {
      EXPECT_LT(t[k - 1].order, t[k].order);
    }
  }
  EXPECT_LT(std::abs(t[0].richardson), std::abs(f[0]));
}

TEST(GridConvergence, BadInputThrows) {
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, 2}, 2.0), std::invalid_argument);
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, 2, 3}, 1.0), std::invalid_argument);
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, 2, 3}, std::vector<double>{1, 1, 2}),
               std::invalid_argument);
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}),
               std::invalid_argument);
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, NAN, 3}, 2.0), std::invalid_argument);
  GridConvergenceOptions o;
  o.scale = -1;
  EXPECT_THROW((void)AnalyseGridConvergence(std::vector<double>{1, 2, 3}, 2.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace shotdyn
