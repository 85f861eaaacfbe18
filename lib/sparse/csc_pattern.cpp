#include "lib/sparse/csc_pattern.h"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <cstdlib>

namespace shotdyn {

CscPattern::Index CscPattern::Find(Index row, Index col) const {
  if (row < 0 || col < 0 || row >= n_ || col >= n_) return -1;
  const auto begin = row_indices_.begin() + col_ptrs_[static_cast<size_t>(col)];
  const auto end = row_indices_.begin() + col_ptrs_[static_cast<size_t>(col) + 1];
  const auto it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) return -1;
  return static_cast<Index>(it - row_indices_.begin());
}

CscPattern::Index CscPattern::At(Index row, Index col) const {
  const Index k = Find(row, col);
  if (k < 0) {
    std::fprintf(stderr, "shotdyn: internal error: entry (%lld, %lld) missing from the Jacobian pattern\n",
                 static_cast<long long>(row), static_cast<long long>(col));
    std::abort();
  }
  return k;
}

void PatternBuilder::Add(CscPattern::Index row, CscPattern::Index col) {
  assert(row >= 0 && row < n_ && col >= 0 && col < n_);
  entries_.emplace_back(col, row);
}

void PatternBuilder::AddBlock(std::span<const CscPattern::Index> rows, std::span<const CscPattern::Index> cols) {
  for (auto c : cols)
    for (auto r : rows) Add(r, c);
}

CscPattern PatternBuilder::Build() const {
  auto entries = entries_;
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  CscPattern p;
  p.n_ = n_;
  p.col_ptrs_.assign(static_cast<size_t>(n_) + 1, 0);
  p.row_indices_.reserve(entries.size());
  for (const auto& [col, row] : entries) {
    ++p.col_ptrs_[static_cast<size_t>(col) + 1];
    p.row_indices_.push_back(row);
  }
  for (size_t c = 0; c < static_cast<size_t>(n_); ++c) p.col_ptrs_[c + 1] += p.col_ptrs_[c];
  return p;
}

BlockScatter::BlockScatter(const CscPattern& pattern, std::span<const CscPattern::Index> rows,
                           std::span<const CscPattern::Index> cols)
    : n_rows_(static_cast<int>(rows.size())), n_cols_(static_cast<int>(cols.size())) {
  index_.resize(rows.size() * cols.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < cols.size(); ++j) index_[i * cols.size() + j] = pattern.At(rows[i], cols[j]);
}

}  // namespace shotdyn
