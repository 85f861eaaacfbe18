#pragma once
// Block Schur complement of a Newton matrix on its kinematic unknowns (issue 17).
// Private to solvers/ida; no SUNDIALS types.
//
// Split the unknowns into E (eliminated) and R (kept). With J_EE block-diagonal,
//
//   [J_EE J_ER] [x_E]   [b_E]        S x_R = b_R − J_RE J_EE⁻¹ b_E,     S = J_RR − J_RE J_EE⁻¹ J_ER,
//   [J_RE J_RR] [x_R] = [b_R]   ⇔    x_E = J_EE⁻¹ (b_E − J_ER x_R).
//
// This is exact algebra, not an approximation. For the shot (node layout in
// models/shot/contribution.h) the candidates are the positions p and orientations q: their rows
// p′ − v (+ μ for a constraint pin) and q′ − ½ q ⊗ (0, ω) − α(1 − |q|²) q touch only the node's own
// p (cj·I) and q (a 4×4 block) among the candidates, so J_EE splits into 1×1 and 4×4 blocks and S
// lives on the velocities, angular velocities, multipliers and any appended states (6 per node).
//
// Nothing about the shot is assumed: the blocks are the connected components of the candidates'
// graph of J's pattern (entries (i, j) with i and j both candidates, with row i paired with
// unknown i), so J_EE is block-diagonal by construction. A component larger than kMaxBlock, or a
// candidate whose own diagonal entry is not on the pattern, goes back to R.
// The pattern of S (J_RR's, plus every block's R_b × C_b fill) and every scatter map are built
// once; Assemble only does dense block arithmetic and writes S's values.
// Reduce, once per Newton iteration, is bound by the memory it streams (J_RE: 2.7 MB at 1600
// elements). It works on panels, maximal runs of consecutive blocks with the same R_b (a
// node's three p blocks and its q block): their rows are read and written once, each block's
// J_RE z_b subtracted in block order, so every row sees the same operations in the same order
// as block after block (the results are bitwise those of the per-block loop).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lib/sparse/csc_pattern.h"

namespace shotdyn {

class KinematicSchur {
 public:
  using Index = CscPattern::Index;
  /// Largest block of J_EE inverted densely (the shot's largest is a quaternion's 4).
  static constexpr int kMaxBlock = 8;

  /// `candidate[i]`: unknown i (and row i) may be eliminated; size pattern.Cols().
  KinematicSchur(const CscPattern& pattern, const std::vector<bool>& candidate);

  /// Pattern of S on the kept unknowns (in increasing global order).
  [[nodiscard]] const CscPattern& ReducedPattern() const { return reduced_; }
  /// Global index of each kept unknown (the reduced system's unknown r is Kept()[r]).
  [[nodiscard]] std::span<const Index> Kept() const { return kept_; }
  [[nodiscard]] size_t EliminatedCount() const { return eliminated_.size(); }
  /// Candidates that had to stay in R (in too large a block, or without their diagonal entry).
  [[nodiscard]] size_t CandidatesKept() const { return candidates_kept_; }
  /// Blocks of J_EE, and the panels they form (runs of consecutive blocks with the same R_b).
  [[nodiscard]] size_t BlockCount() const { return blocks_.size(); }
  [[nodiscard]] size_t PanelCount() const { return panels_.size(); }

  /// S's values (ReducedPattern() order) from J's (pattern order), keeping J_EE⁻¹, J_RE and
  /// J_EE⁻¹ J_ER for Reduce / BackSubstitute. False if a block of J_EE is singular.
  [[nodiscard]] bool Assemble(std::span<const double> j_values, std::span<double> s_values);
  /// rhs_r = b_R − J_RE J_EE⁻¹ b_E (b full size, rhs_r reduced size); keeps J_EE⁻¹ b_E.
  void Reduce(std::span<const double> b, std::span<double> rhs_r);
  /// x (full size) from the reduced solution x_r: x_R = x_r, x_E = J_EE⁻¹ b_E − J_EE⁻¹ J_ER x_R,
  /// with b the one last given to Reduce. x may be the b given to Reduce.
  void BackSubstitute(std::span<const double> x_r, std::span<double> x) const;

 private:
  struct Block {
    size_t e0 = 0;       // first of its unknowns in eliminated_ / z_
    int k = 0;           // size
    size_t b0 = 0;       // its k × k entries in b_pos_ / inverse_
    size_t r0 = 0, nr = 0;  // its rows R_b in rows_ (reduced indices); J_RE positions in re_pos_ (nr × k)
    size_t c0 = 0, nc = 0;  // its columns C_b in cols_ (reduced indices); J_ER positions in er_pos_ (k × nc)
    size_t re0 = 0;      // offset in re_pos_ / re_ (nr × k, column-major)
    size_t er0 = 0;      // offset in er_pos_ / x_ (k × nc, row-major)
    size_t s0 = 0;       // offset in s_pos_ (nr × nc, row-major)
  };

  /// A maximal run of consecutive blocks [first, end) with the same R_b (Reduce's unit).
  struct Panel {
    size_t first = 0, end = 0;
    size_t r0 = 0, nr = 0;  // the shared R_b in rows_ (the first block's)
    size_t rows0 = 0;       // the same rows in panel_rows_
  };

  CscPattern reduced_;
  std::vector<Index> kept_;        // reduced → global
  std::vector<Index> eliminated_;  // eliminated unknowns, block by block
  size_t candidates_kept_ = 0;
  std::vector<Block> blocks_;
  std::vector<Panel> panels_;
  std::vector<Index> rr_from_;     // J positions of J_RR entries ...
  std::vector<Index> rr_to_;       // ... and their S positions
  std::vector<Index> b_pos_;       // J positions of each block's k × k entries (−1: structurally 0)
  std::vector<Index> rows_, cols_; // R_b, C_b (reduced indices)
  std::vector<Index> re_pos_, er_pos_, s_pos_;
  // Numeric state of the last Assemble / Reduce.
  std::vector<double> inverse_;    // J_EE⁻¹, block by block (k × k, row-major)
  std::vector<double> re_;         // J_RE values (nr × k per block)
  std::vector<double> x_;          // J_EE⁻¹ J_ER (k × nc per block)
  std::vector<double> z_;          // J_EE⁻¹ b_E
  std::vector<double> work_;       // one block's J_ER, kMaxBlock × (largest nc)
  std::vector<double> acc_;        // Reduce: a panel's rows of rhs (largest nr)
  /// What Reduce and BackSubstitute read of a block (Block's offsets, in 32 bits).
  struct SolveBlock {
    std::uint32_t e0, b0, re0, er0, c0, k, nc;
  };
  std::vector<SolveBlock> solve_blocks_;
  std::vector<std::uint32_t> panel_rows_;  // each panel's R_b once (reduced indices)
  std::vector<std::uint32_t> eliminated32_, cols32_;  // eliminated_ and cols_ in 32 bits
};

}  // namespace shotdyn
