#include "solvers/ida/kinematic_schur.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace shotdyn {
namespace {

using Index = CscPattern::Index;

Index Root(std::vector<Index>& parent, Index i) {
  while (parent[static_cast<size_t>(i)] != i) {
    parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    i = parent[static_cast<size_t>(i)];
  }
  return i;
}

/// The inverse of the k × k row-major `a` (overwritten) into `inv`, by Gauss–Jordan elimination
/// with partial pivoting on [a | I]; false if a pivot is zero or not finite (the block is singular).
bool InvertSmall(double* a, double* inv, int k) {
  if (k == 1) {
    if (!(std::isfinite(a[0]) && a[0] != 0.0)) return false;
    inv[0] = 1.0 / a[0];
    return true;
  }
  for (int i = 0; i < k * k; ++i) inv[i] = 0.0;
  for (int i = 0; i < k; ++i) inv[i * k + i] = 1.0;
  for (int c = 0; c < k; ++c) {
    int p = c;
    for (int r = c + 1; r < k; ++r)
      if (std::abs(a[r * k + c]) > std::abs(a[p * k + c])) p = r;
    const double pivot = a[p * k + c];
    if (!(std::isfinite(pivot) && pivot != 0.0)) return false;
    if (p != c)
      for (int j = 0; j < k; ++j) {
        std::swap(a[p * k + j], a[c * k + j]);
        std::swap(inv[p * k + j], inv[c * k + j]);
      }
    const double scale = 1.0 / pivot;
    for (int j = 0; j < k; ++j) {
      a[c * k + j] *= scale;
      inv[c * k + j] *= scale;
    }
    for (int r = 0; r < k; ++r) {
      const double f = a[r * k + c];
      if (r == c || f == 0.0) continue;
      for (int j = 0; j < k; ++j) {
        a[r * k + j] -= f * a[c * k + j];
        inv[r * k + j] -= f * inv[c * k + j];
      }
    }
  }
  return true;
}

/// acc_a −= ((0 + re_a,0 z_0) + re_a,1 z_1) + … for the nr rows of one block's column-major
/// J_RE (nr × K): each row's operations in that order; the rows are independent, so the
/// compiler vectorises across them (the K-term sum of a row stays in a register).
template <int K>
void SubtractBlock(const double* re, const double* z, size_t nr, double* acc) {
  for (size_t a = 0; a < nr; ++a) {
    double sum = 0.0;
    for (size_t l = 0; l < static_cast<size_t>(K); ++l) sum += re[l * nr + a] * z[l];
    acc[a] -= sum;
  }
}

template <int... K>
void SubtractBlockOfSize(int k, const double* re, const double* z, size_t nr, double* acc,
                         std::integer_sequence<int, K...>) {
  ((k == K + 1 ? SubtractBlock<K + 1>(re, z, nr, acc) : void()), ...);
}

/// `v` as the 32-bit index Reduce and BackSubstitute stream (their cost is the memory they read).
std::uint32_t Narrow(size_t v) {
  if (v > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("KinematicSchur: a Newton matrix too large for 32-bit block offsets");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

KinematicSchur::KinematicSchur(const CscPattern& pattern, const std::vector<bool>& candidate) {
  const Index n = pattern.Cols();
  assert(static_cast<Index>(candidate.size()) == n);
  const auto col_ptrs = pattern.ColumnPointers();
  const auto row_idx = pattern.RowIndices();
  const auto N = static_cast<size_t>(n);

  // 1. Candidates with their diagonal entry, grouped into the connected components of J_EE.
  std::vector<bool> in_e(N, false);
  for (size_t i = 0; i < N; ++i) in_e[i] = candidate[i] && pattern.Find(static_cast<Index>(i), static_cast<Index>(i)) >= 0;
  std::vector<Index> parent(N);
  std::iota(parent.begin(), parent.end(), Index{0});
  for (size_t j = 0; j < N; ++j) {
    if (!in_e[j]) continue;
    for (auto k = col_ptrs[j]; k < col_ptrs[j + 1]; ++k) {
      const Index i = row_idx[static_cast<size_t>(k)];
      if (!in_e[static_cast<size_t>(i)]) continue;
      const Index a = Root(parent, i), b = Root(parent, static_cast<Index>(j));
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<int> component_size(N, 0);
  for (size_t i = 0; i < N; ++i)
    if (in_e[i]) ++component_size[static_cast<size_t>(Root(parent, static_cast<Index>(i)))];
  for (size_t i = 0; i < N; ++i)
    if (in_e[i] && component_size[static_cast<size_t>(Root(parent, static_cast<Index>(i)))] > kMaxBlock) in_e[i] = false;
  for (size_t i = 0; i < N; ++i)
    if (candidate[i] && !in_e[i]) ++candidates_kept_;

  // 2. Numbering: kept unknowns in global order; blocks in the order of their first unknown.
  std::vector<Index> reduced(N, -1);
  std::vector<int> block_of(N, -1);
  std::vector<int> local(N, -1);
  std::vector<int> block_of_root(N, -1);
  std::vector<std::vector<Index>> members;
  for (size_t i = 0; i < N; ++i) {
    if (!in_e[i]) {
      reduced[i] = static_cast<Index>(kept_.size());
      kept_.push_back(static_cast<Index>(i));
      continue;
    }
    const auto root = static_cast<size_t>(Root(parent, static_cast<Index>(i)));
    if (block_of_root[root] < 0) {
      block_of_root[root] = static_cast<int>(members.size());
      members.emplace_back();
    }
    block_of[i] = block_of_root[root];
    local[i] = static_cast<int>(members[static_cast<size_t>(block_of[i])].size());
    members[static_cast<size_t>(block_of[i])].push_back(static_cast<Index>(i));
  }

  // 3. One pass over J: J_RR entries, and each block's J_EE, J_RE and J_ER entries.
  const size_t nb = members.size();
  blocks_.resize(nb);
  std::vector<std::vector<std::tuple<Index, int, Index>>> re(nb), er(nb);  // (reduced row, local, pos) / (local, reduced col, pos)
  for (size_t b = 0, e0 = 0, b0 = 0; b < nb; ++b) {
    Block& block = blocks_[b];
    block.k = static_cast<int>(members[b].size());
    block.e0 = e0;
    block.b0 = b0;
    e0 += members[b].size();
    b0 += members[b].size() * members[b].size();
    eliminated_.insert(eliminated_.end(), members[b].begin(), members[b].end());
  }
  b_pos_.assign(blocks_.empty() ? 0 : blocks_.back().b0 + static_cast<size_t>(blocks_.back().k * blocks_.back().k), -1);
  PatternBuilder builder(static_cast<Index>(kept_.size()));
  std::vector<std::pair<Index, Index>> rr;  // (J position, reduced row), column known from the loop
  std::vector<Index> rr_col;
  for (size_t j = 0; j < N; ++j) {
    for (auto k = col_ptrs[j]; k < col_ptrs[j + 1]; ++k) {
      const auto i = static_cast<size_t>(row_idx[static_cast<size_t>(k)]);
      if (!in_e[i] && !in_e[j]) {
        builder.Add(reduced[i], reduced[j]);
        rr.emplace_back(k, reduced[i]);
        rr_col.push_back(reduced[j]);
      } else if (!in_e[i]) {
        re[static_cast<size_t>(block_of[j])].emplace_back(reduced[i], local[j], k);
      } else if (!in_e[j]) {
        er[static_cast<size_t>(block_of[i])].emplace_back(local[i], reduced[j], k);
      } else {
        assert(block_of[i] == block_of[j]);  // components: no J_EE entry between blocks
        const Block& block = blocks_[static_cast<size_t>(block_of[i])];
        b_pos_[block.b0 + static_cast<size_t>(local[i] * block.k + local[j])] = k;
      }
    }
  }

  // 4. Each block's R_b (rows of J_RE) and C_b (columns of J_ER); S gets R_b × C_b.
  size_t max_nc = 0;
  for (size_t b = 0; b < nb; ++b) {
    Block& block = blocks_[b];
    block.r0 = rows_.size();
    for (const auto& [r, l, k] : re[b]) rows_.push_back(r);
    std::sort(rows_.begin() + static_cast<std::ptrdiff_t>(block.r0), rows_.end());
    rows_.erase(std::unique(rows_.begin() + static_cast<std::ptrdiff_t>(block.r0), rows_.end()), rows_.end());
    block.nr = rows_.size() - block.r0;
    block.c0 = cols_.size();
    for (const auto& [l, c, k] : er[b]) cols_.push_back(c);
    std::sort(cols_.begin() + static_cast<std::ptrdiff_t>(block.c0), cols_.end());
    cols_.erase(std::unique(cols_.begin() + static_cast<std::ptrdiff_t>(block.c0), cols_.end()), cols_.end());
    block.nc = cols_.size() - block.c0;
    max_nc = std::max(max_nc, block.nc);
    const auto kk = static_cast<size_t>(block.k);
    block.er0 = er_pos_.size();
    er_pos_.resize(er_pos_.size() + kk * block.nc, -1);
    const auto col_begin = cols_.begin() + static_cast<std::ptrdiff_t>(block.c0);
    for (const auto& [l, c, k] : er[b]) {
      const auto ci = static_cast<size_t>(std::lower_bound(col_begin, cols_.end(), c) - col_begin);
      er_pos_[block.er0 + static_cast<size_t>(l) * block.nc + ci] = k;
    }
    for (size_t a = 0; a < block.nr; ++a)
      for (size_t c = 0; c < block.nc; ++c) builder.Add(rows_[block.r0 + a], cols_[block.c0 + c]);
  }

  // 5. Panels: each maximal run of consecutive blocks with one and the same R_b. Each block's
  // J_RE is column-major (nr × k), a panel's blocks side by side, so Reduce visits the rows once.
  const auto same_rows = [&](const Block& a, const Block& b) {
    return a.nr == b.nr && std::equal(rows_.begin() + static_cast<std::ptrdiff_t>(a.r0),
                                      rows_.begin() + static_cast<std::ptrdiff_t>(a.r0 + a.nr),
                                      rows_.begin() + static_cast<std::ptrdiff_t>(b.r0));
  };
  size_t max_nr = 0;
  for (size_t b = 0; b < nb; ++b) {
    if (b == 0 || !same_rows(blocks_[b - 1], blocks_[b])) {
      Panel panel;
      panel.first = b;
      panel.r0 = blocks_[b].r0;
      panel.nr = blocks_[b].nr;
      panels_.push_back(panel);
      max_nr = std::max(max_nr, panel.nr);
    }
    panels_.back().end = b + 1;
    Block& block = blocks_[b];
    const auto kk = static_cast<size_t>(block.k);
    block.re0 = re_pos_.size();
    re_pos_.resize(re_pos_.size() + block.nr * kk, -1);
    const auto row_begin = rows_.begin() + static_cast<std::ptrdiff_t>(block.r0);
    const auto row_end = row_begin + static_cast<std::ptrdiff_t>(block.nr);
    for (const auto& [r, l, k] : re[b]) {
      const auto ri = static_cast<size_t>(std::lower_bound(row_begin, row_end, r) - row_begin);
      re_pos_[block.re0 + static_cast<size_t>(l) * block.nr + ri] = k;
    }
  }
  acc_.assign(max_nr, 0.0);
  // What Reduce and BackSubstitute read per solve, in 32 bits: they are bound by the memory
  // they stream (at 1600 elements J_RE alone is 2.7 MB), so the indices and offsets are kept small.
  for (Panel& panel : panels_) {
    panel.rows0 = panel_rows_.size();
    for (size_t a = 0; a < panel.nr; ++a) panel_rows_.push_back(Narrow(static_cast<size_t>(rows_[panel.r0 + a])));
  }
  for (const Block& block : blocks_)
    solve_blocks_.push_back({Narrow(block.e0), Narrow(block.b0), Narrow(block.re0), Narrow(block.er0), Narrow(block.c0),
                             Narrow(static_cast<size_t>(block.k)), Narrow(block.nc)});
  for (const Index i : eliminated_) eliminated32_.push_back(Narrow(static_cast<size_t>(i)));
  for (const Index c : cols_) cols32_.push_back(Narrow(static_cast<size_t>(c)));
  reduced_ = builder.Build();

  // 6. S positions of J_RR's entries and of every block's fill.
  rr_from_.reserve(rr.size());
  rr_to_.reserve(rr.size());
  for (size_t m = 0; m < rr.size(); ++m) {
    rr_from_.push_back(rr[m].first);
    rr_to_.push_back(reduced_.At(rr[m].second, rr_col[m]));
  }
  for (Block& block : blocks_) {
    block.s0 = s_pos_.size();
    for (size_t a = 0; a < block.nr; ++a)
      for (size_t c = 0; c < block.nc; ++c) s_pos_.push_back(reduced_.At(rows_[block.r0 + a], cols_[block.c0 + c]));
  }
  inverse_.assign(b_pos_.size(), 0.0);
  re_.assign(re_pos_.size(), 0.0);
  x_.assign(er_pos_.size(), 0.0);
  z_.assign(eliminated_.size(), 0.0);
  work_.assign(static_cast<size_t>(kMaxBlock) * max_nc, 0.0);
}

bool KinematicSchur::Assemble(std::span<const double> j, std::span<double> s) {
  std::fill(s.begin(), s.end(), 0.0);
  for (size_t m = 0; m < rr_from_.size(); ++m) s[static_cast<size_t>(rr_to_[m])] = j[static_cast<size_t>(rr_from_[m])];
  const auto value = [&](Index pos) { return pos >= 0 ? j[static_cast<size_t>(pos)] : 0.0; };
  for (const Block& block : blocks_) {
    const auto k = static_cast<size_t>(block.k);
    std::array<double, static_cast<size_t>(kMaxBlock * kMaxBlock)> j_ee{};
    for (size_t m = 0; m < k * k; ++m) j_ee[m] = value(b_pos_[block.b0 + m]);
    double* inv = inverse_.data() + block.b0;
    if (!InvertSmall(j_ee.data(), inv, block.k)) return false;
    // X = J_EE⁻¹ J_ER (k × nc).
    double* er = work_.data();
    for (size_t m = 0; m < k * block.nc; ++m) er[m] = value(er_pos_[block.er0 + m]);
    double* x = x_.data() + block.er0;
    for (size_t a = 0; a < k; ++a)
      for (size_t c = 0; c < block.nc; ++c) {
        double sum = 0.0;
        for (size_t l = 0; l < k; ++l) sum += inv[a * k + l] * er[l * block.nc + c];
        x[a * block.nc + c] = sum;
      }
    // S[R_b, C_b] −= J_RE X.
    double* re = re_.data() + block.re0;  // column-major: (a, l) at l·nr + a
    for (size_t m = 0; m < block.nr * k; ++m) re[m] = value(re_pos_[block.re0 + m]);
    const Index* s_pos = s_pos_.data() + block.s0;
    for (size_t a = 0; a < block.nr; ++a)
      for (size_t c = 0; c < block.nc; ++c) {
        double sum = 0.0;
        for (size_t l = 0; l < k; ++l) sum += re[l * block.nr + a] * x[l * block.nc + c];
        s[static_cast<size_t>(s_pos[a * block.nc + c])] -= sum;
      }
  }
  return true;
}

void KinematicSchur::Reduce(std::span<const double> b, std::span<double> rhs) {
  for (size_t r = 0; r < kept_.size(); ++r) rhs[r] = b[static_cast<size_t>(kept_[r])];
  double* acc = acc_.data();
  for (const Panel& panel : panels_) {
    // Row a of the panel gets, block after block, rhs_a −= (((0 + J_a,0 z_0) + J_a,1 z_1) + …):
    // the operations, in their order, of one block after the other, the panel's rows read and
    // written once.
    const size_t nr = panel.nr;
    const std::uint32_t* rows = panel_rows_.data() + panel.rows0;
    for (size_t a = 0; a < nr; ++a) acc[a] = rhs[rows[a]];
    for (size_t bi = panel.first; bi < panel.end; ++bi) {
      const SolveBlock& block = solve_blocks_[bi];
      const size_t k = block.k;
      const double* inv = inverse_.data() + block.b0;
      double* z = z_.data() + block.e0;
      const std::uint32_t* e = eliminated32_.data() + block.e0;
      for (size_t m = 0; m < k; ++m) {
        double zm = 0.0;
        for (size_t l = 0; l < k; ++l) zm += inv[m * k + l] * b[e[l]];
        z[m] = zm;
      }
      SubtractBlockOfSize(static_cast<int>(k), re_.data() + block.re0, z, nr, acc, std::make_integer_sequence<int, kMaxBlock>{});
    }
    for (size_t a = 0; a < nr; ++a) rhs[rows[a]] = acc[a];
  }
}

void KinematicSchur::BackSubstitute(std::span<const double> x_r, std::span<double> x) const {
  for (const SolveBlock& block : solve_blocks_) {
    const size_t k = block.k, nc = block.nc;
    const double* z = z_.data() + block.e0;
    const double* xb = x_.data() + block.er0;
    const std::uint32_t* e = eliminated32_.data() + block.e0;
    const std::uint32_t* cols = cols32_.data() + block.c0;
    for (size_t a = 0; a < k; ++a) {
      double sum = z[a];
      for (size_t c = 0; c < nc; ++c) sum -= xb[a * nc + c] * x_r[cols[c]];
      x[e[a]] = sum;
    }
  }
  for (size_t r = 0; r < kept_.size(); ++r) x[static_cast<size_t>(kept_[r])] = x_r[r];
}

}  // namespace shotdyn
