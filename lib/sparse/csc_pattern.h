#pragma once
// Compressed-sparse-column pattern of a square matrix, built once from a set of
// (row, col) entries and then only read. Indices are 64-bit to match SUNDIALS'
// sunindextype on Debian (see docs/theory.md, "Sparse assembly").

#include <cstdint>
#include <span>
#include <vector>

namespace shotdyn {

class CscPattern {
 public:
  using Index = std::int64_t;

  CscPattern() = default;

  [[nodiscard]] Index Rows() const { return n_; }
  [[nodiscard]] Index Cols() const { return n_; }
  [[nodiscard]] Index NonZeros() const { return static_cast<Index>(row_indices_.size()); }
  /// Column pointers, size n + 1.
  [[nodiscard]] std::span<const Index> ColumnPointers() const { return col_ptrs_; }
  /// Row index of each non-zero, sorted within each column.
  [[nodiscard]] std::span<const Index> RowIndices() const { return row_indices_; }

  /// Position of entry (row, col) in the value array, or -1 if not in the pattern.
  [[nodiscard]] Index Find(Index row, Index col) const;
  /// As Find, but a missing entry is a broken invariant (aborts).
  [[nodiscard]] Index At(Index row, Index col) const;

 private:
  friend class PatternBuilder;
  Index n_ = 0;
  std::vector<Index> col_ptrs_;
  std::vector<Index> row_indices_;
};

/// Collects entries (duplicates allowed) and produces the sorted, unique CSC pattern.
class PatternBuilder {
 public:
  explicit PatternBuilder(CscPattern::Index n) : n_(n) {}
  void Add(CscPattern::Index row, CscPattern::Index col);
  /// Adds the dense block rows × cols.
  void AddBlock(std::span<const CscPattern::Index> rows, std::span<const CscPattern::Index> cols);
  [[nodiscard]] CscPattern Build() const;

 private:
  CscPattern::Index n_;
  std::vector<std::pair<CscPattern::Index, CscPattern::Index>> entries_;  // (col, row)
};

/// Scatter map of one dense local block into the global value array:
/// index(i, j) is the position of (rows[i], cols[j]); built once at model build time.
class BlockScatter {
 public:
  BlockScatter() = default;
  BlockScatter(const CscPattern& pattern, std::span<const CscPattern::Index> rows,
               std::span<const CscPattern::Index> cols);
  [[nodiscard]] int RowCount() const { return n_rows_; }
  [[nodiscard]] int ColCount() const { return n_cols_; }
  [[nodiscard]] CscPattern::Index operator()(int i, int j) const {
    return index_[static_cast<size_t>(i * n_cols_ + j)];
  }

 private:
  int n_rows_ = 0;
  int n_cols_ = 0;
  std::vector<CscPattern::Index> index_;  // row-major
};

}  // namespace shotdyn
