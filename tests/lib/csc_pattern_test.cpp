// The CSC pattern and block scatter maps against a dense reference.

#include "lib/sparse/csc_pattern.h"

#include <random>
#include <set>

#include <gtest/gtest.h>

namespace shotdyn {
namespace {

TEST(CscPattern, SortedUniqueEntriesAndFind) {
  PatternBuilder b(5);
  const std::vector<std::pair<int, int>> entries = {{0, 0}, {3, 0}, {1, 0}, {3, 0}, {4, 4}, {2, 3}, {0, 3}};
  for (auto [r, c] : entries) b.Add(r, c);
  const CscPattern p = b.Build();
  EXPECT_EQ(p.NonZeros(), 6);  // one duplicate removed
  const std::vector<CscPattern::Index> expected_ptr = {0, 3, 3, 3, 5, 6};
  EXPECT_EQ(std::vector<CscPattern::Index>(p.ColumnPointers().begin(), p.ColumnPointers().end()), expected_ptr);
  const std::vector<CscPattern::Index> expected_rows = {0, 1, 3, 0, 2, 4};
  EXPECT_EQ(std::vector<CscPattern::Index>(p.RowIndices().begin(), p.RowIndices().end()), expected_rows);
  EXPECT_EQ(p.Find(3, 0), 2);
  EXPECT_EQ(p.Find(2, 0), -1);
  EXPECT_EQ(p.Find(2, 3), 4);
  EXPECT_EQ(p.Find(7, 0), -1);
}

TEST(CscPattern, BlockScatterAddressesEveryEntryOfTheBlock) {
  std::mt19937 rng(9);
  const int n = 40;
  PatternBuilder b(n);
  std::vector<CscPattern::Index> rows = {3, 17, 5}, cols = {0, 39, 12, 13};
  b.AddBlock(rows, cols);
  std::uniform_int_distribution<int> u(0, n - 1);
  std::set<std::pair<int, int>> extra;
  for (int i = 0; i < 200; ++i) b.Add(u(rng), u(rng));
  const CscPattern p = b.Build();
  const BlockScatter s(p, rows, cols);
  // Scatter a dense block and read it back through the pattern.
  std::vector<double> values(static_cast<size_t>(p.NonZeros()), 0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) values[static_cast<size_t>(s(i, j))] += 10.0 * i + j + 1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      const auto k = p.Find(rows[static_cast<size_t>(i)], cols[static_cast<size_t>(j)]);
      ASSERT_GE(k, 0);
      EXPECT_EQ(values[static_cast<size_t>(k)], 10.0 * i + j + 1);
    }
}

}  // namespace
}  // namespace shotdyn
