#pragma once
// Assembler: the residual F(t, y, y') and the Jacobian ∂F/∂y + cj ∂F/∂y' of a list of
// contributions (models/shot/contribution.h) on one fixed CSC pattern. The pattern and every
// scatter map (local row → global row, local entry → position in the value array) are built
// once, from the contributions' footprints, in the constructor; an evaluation only adds the
// local arrays through them, in list order, and neither searches nor allocates. A segmented
// contribution (contribution.h, "Segments") has one footprint per segment, all in the pattern;
// only its active segment is evaluated and added.

#include <memory>
#include <span>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/sparse/csc_pattern.h"
#include "models/shot/contribution.h"

namespace shotdyn {

class Assembler {
 public:
  /// `size` unknowns (= equations). Throws std::invalid_argument for a footprint outside the
  /// state or larger than kMaxLocalRows / kMaxLocalEntries.
  Assembler(int size, std::vector<std::unique_ptr<Contribution>> contributions);

  [[nodiscard]] int Size() const { return size_; }
  [[nodiscard]] const CscPattern& Pattern() const { return pattern_; }
  [[nodiscard]] size_t ContributionCount() const { return contributions_.size(); }
  [[nodiscard]] const Contribution& ContributionAt(size_t i) const { return *contributions_[i]; }

  /// r = Σ contributions, each row summed in list order; kRecoverable if any value is not finite.
  [[nodiscard]] EvalStatus Residual(double t, std::span<const double> y, std::span<const double> yp,
                                    std::span<double> r) const;
  /// values = Σ local Jacobians on Pattern(); kRecoverable if any value is not finite.
  [[nodiscard]] EvalStatus Jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                                    std::span<double> values) const;

 private:
  using Index = CscPattern::Index;
  /// Index of contribution i's footprint for its active segment (0 for an ordinary one).
  [[nodiscard]] size_t ActiveFootprint(size_t i, int segment) const;
  int size_;
  std::vector<std::unique_ptr<Contribution>> contributions_;
  CscPattern pattern_;
  // Contribution i owns footprints k ∈ [footprint_begin_[i], footprint_begin_[i + 1]) (one for
  // an ordinary contribution, one per segment for a segmented one). Footprint k's rows are
  // rows_[row_begin_[k] .. row_begin_[k + 1]), its entries' positions in the value array
  // scatter_[entry_begin_[k] .. entry_begin_[k + 1]).
  std::vector<Index> rows_, scatter_;
  std::vector<size_t> footprint_begin_, row_begin_, entry_begin_;
  std::vector<const SegmentedContribution*> segmented_;  // per contribution, null when ordinary
  // Per footprint: its rows are one ascending run that no earlier footprint touches (a node's
  // inertia), so its local residual is written straight into r, bitwise as if added; never
  // a segment of a segmented contribution.
  std::vector<char> residual_in_place_;
  // What Residual reads per contribution, in one record rather than from five arrays (the
  // residual is the hot loop: thousands of contributions, each a few tens of nanoseconds).
  struct ResidualSlot {
    const Contribution* contribution;
    const SegmentedContribution* segmented;  // null when ordinary; then the fields below apply
    size_t row_begin, row_count;             // its rows: rows_[row_begin .. row_begin + row_count)
    bool in_place;                           // residual_in_place_ of its footprint
  };
  std::vector<ResidualSlot> residual_slots_;
};

}  // namespace shotdyn
