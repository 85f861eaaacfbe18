// The block Schur complement (solvers/ida/kinematic_schur.h) on a small hand-made pattern with
// no shot in it: 1×1 and 4×4 blocks of J_EE, consecutive blocks with one and the same rows of
// J_RE (one panel), blocks whose rows differ, and equal rows on blocks that are not
// consecutive (not one panel); the solve through it against Gaussian elimination on the whole
// J. (tests/models/reduced_klu_test.cpp does the same on real Newton matrices of fired rounds.)

#include "solvers/ida/kinematic_schur.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "solvers/ida/reduced_klu.h"

namespace shotdyn {
namespace {

using Index = CscPattern::Index;

// Unknowns 0..9 are candidates, 10..13 are not.
//   blocks {0}, {1}, {2}, {3, 4, 5, 6}: J_RE rows {10, 11} each  -> one panel
//   block {7}: rows {10};  block {8}: rows {11};  block {9}: rows {10}  -> three panels
std::vector<std::pair<Index, Index>> Entries() {
  std::vector<std::pair<Index, Index>> e;
  for (Index i = 0; i < 14; ++i) e.emplace_back(i, i);
  for (Index i = 3; i < 7; ++i)
    for (Index j = 3; j < 7; ++j) e.emplace_back(i, j);
  for (Index j = 0; j < 3; ++j) {
    e.emplace_back(10, j);
    e.emplace_back(11, j);
  }
  // The 4×4 block's J_RE misses some entries: its rows are the union {10, 11}.
  for (const auto& [i, j] : {std::pair<Index, Index>{10, 3}, {11, 3}, {10, 4}, {11, 5}, {10, 6}, {11, 6}}) e.emplace_back(i, j);
  e.emplace_back(10, 7);
  e.emplace_back(11, 8);
  e.emplace_back(10, 9);
  // J_ER.
  for (const auto& [i, j] : {std::pair<Index, Index>{0, 12}, {1, 13}, {2, 12}, {2, 13}, {3, 12}, {4, 13}, {5, 12}, {6, 13},
                            {7, 13}, {8, 12}, {9, 10}})
    e.emplace_back(i, j);
  for (Index i = 10; i < 14; ++i)
    for (Index j = 10; j < 14; ++j) e.emplace_back(i, j);
  return e;
}

CscPattern Pattern() {
  PatternBuilder builder(14);
  for (const auto& [i, j] : Entries()) builder.Add(i, j);
  return builder.Build();
}

/// x = A⁻¹ b for the dense row-major n × n `a`, by Gaussian elimination with partial pivoting.
std::vector<double> DenseSolve(std::vector<double> a, std::vector<double> b) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[p * n + c])) p = r;
    for (size_t j = 0; j < n; ++j) std::swap(a[p * n + j], a[c * n + j]);
    std::swap(b[p], b[c]);
    for (size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      for (size_t j = c; j < n; ++j) a[r * n + j] -= f * a[c * n + j];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(n);
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t j = i + 1; j < n; ++j) s -= a[i * n + j] * x[j];
    x[i] = s / a[i * n + i];
  }
  return x;
}

TEST(KinematicSchurTest, ConsecutiveBlocksWithTheSameRowsFormOnePanel) {
  const CscPattern pattern = Pattern();
  std::vector<bool> candidate(14, false);
  for (size_t i = 0; i < 10; ++i) candidate[i] = true;
  const KinematicSchur schur(pattern, candidate);
  EXPECT_EQ(schur.EliminatedCount(), 10u);
  EXPECT_EQ(schur.CandidatesKept(), 0u);
  EXPECT_EQ(schur.BlockCount(), 7u);  // {0} {1} {2} {3..6} {7} {8} {9}
  EXPECT_EQ(schur.PanelCount(), 4u);  // {0} {1} {2} {3..6} | {7} | {8} | {9}
}

TEST(KinematicSchurTest, SolvesLikeGaussianEliminationOnTheWholeMatrix) {
  const CscPattern pattern = Pattern();
  std::vector<bool> candidate(14, false);
  for (size_t i = 0; i < 10; ++i) candidate[i] = true;
  ReducedKlu reduced(pattern, candidate, 0);
  ASSERT_EQ(reduced.ReducedSize(), 4u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> values(static_cast<size_t>(pattern.NonZeros())), dense(14 * 14, 0.0), b(14), x(14);
    const auto col_ptrs = pattern.ColumnPointers();
    const auto rows = pattern.RowIndices();
    for (size_t j = 0; j < 14; ++j)
      for (auto k = col_ptrs[j]; k < col_ptrs[j + 1]; ++k) {
        const auto i = static_cast<size_t>(rows[static_cast<size_t>(k)]);
        // Diagonal 4 + u against at most 7 off-diagonal |u| ≤ 1 per row: well conditioned, and
        // the blocks (1×1 and the 4×4, diagonal 4 + u against 3) are far from singular.
        const double v = i == j ? 4.0 + u(rng) : u(rng);
        values[static_cast<size_t>(k)] = v;
        dense[i * 14 + j] = v;
      }
    for (double& v : b) v = u(rng);
    ASSERT_EQ(reduced.Setup(values), 0);
    ASSERT_EQ(reduced.Solve(b, x), 0);
    const std::vector<double> expected = DenseSolve(dense, b);
    for (size_t i = 0; i < 14; ++i)
      // |x| ≲ 1 and cond(J) ≲ 10 here: two backward-stable solves differ by a few ulps times
      // that; a wrong panel column or a subtraction lost shows at O(0.1).
      EXPECT_NEAR(x[i], expected[i], 1e-13) << "unknown " << i << " trial " << trial;
  }
}

}  // namespace
}  // namespace shotdyn
