#pragma once
// Contribution: one piece of the shot's residual DAE F(t, y, y') = 0 (a node's inertia, a
// beam element, a pin, a spin drive, a load). It declares once, at build time, the residual
// rows it adds to and the Jacobian entries it writes (its Footprint); then, for a state, it
// evaluates its local residual (one value per declared row) and its local Jacobian
// ∂F/∂y + cj ∂F/∂y' (one value per declared entry). The Assembler (models/shot/assembler.h)
// builds the CSC pattern and the scatter maps from the footprints once and adds the local
// arrays into the global ones, in list order, so each global entry sums its contributions in
// a fixed order (the MFEM / Ceres element-kernel split; docs/architecture.md).
//
// A contribution is immutable once built and never allocates while evaluating. It writes
// every value of its local arrays (the assembler does not clear them).
//
// Segments: a contribution whose rows and entries depend on the state (a force at a moving
// axial station acts on whichever element of a beam is under it) derives from
// SegmentedContribution and declares K alternative footprints, one per segment. The pattern
// covers all of them (known in advance, so KLU analyses it once); at each evaluation the
// contribution names its active segment for the state (or none) and only that segment's
// local arrays are computed and added. The other segments' entries stay explicit zeros.

#include <span>
#include <string>
#include <vector>

#include "lib/sparse/csc_pattern.h"
#include "models/loads/load.h"

namespace shotdyn {

inline constexpr int kNodeStateSize = 13;
namespace node_offset {
inline constexpr int kPosition = 0, kVelocity = 3, kOrientation = 6, kAngularVelocity = 10;
}

/// Global row (= column) of component k of block `block` (a node_offset) of node `node`.
[[nodiscard]] inline CscPattern::Index StateRow(int node, int block, int k) {
  return static_cast<CscPattern::Index>(kNodeStateSize) * node + block + k;
}

/// Largest local arrays a contribution may declare: a load on kMaxLoadNodes nodes has
/// 6 rows and 6 × 13 Jacobian columns per node; every other kind is smaller. The assembler
/// keeps its scratch on the stack with these sizes.
inline constexpr int kMaxLocalRows = 6 * kMaxLoadNodes;
inline constexpr int kMaxLocalEntries = kMaxLocalRows * kLoadStateSize * kMaxLoadNodes;

/// The residual rows and Jacobian entries of one contribution, in the order of its local
/// arrays. Rows and entries may repeat (a load acting twice on one node); repeated ones add.
class Footprint {
 public:
  using Index = CscPattern::Index;
  void AddRow(Index row) { rows_.push_back(row); }
  /// Rows `block` .. `block + count − 1` of node `node`.
  void AddNodeRows(int node, int block, int count);
  void AddEntry(Index row, Index col) { entries_.emplace_back(row, col); }
  /// The dense block rows × cols, row by row.
  void AddBlock(std::span<const Index> rows, std::span<const Index> cols);
  [[nodiscard]] const std::vector<Index>& Rows() const { return rows_; }
  [[nodiscard]] const std::vector<std::pair<Index, Index>>& Entries() const { return entries_; }

 private:
  std::vector<Index> rows_;
  std::vector<std::pair<Index, Index>> entries_;  // (row, col)
};

/// Rows `block` .. `block + count − 1` of node `node`, as a list.
[[nodiscard]] std::vector<CscPattern::Index> NodeRows(int node, int block, int count);

/// The point a contribution is evaluated at: time and the whole state (read-only).
struct EvalPoint {
  double t = 0.0;
  std::span<const double> y;
  std::span<const double> yp;
};

class SegmentedContribution;

class Contribution {
 public:
  virtual ~Contribution() = default;

  /// What it is, for messages, e.g. "beam element rod[3]".
  [[nodiscard]] virtual std::string Name() const = 0;

  /// The rows and Jacobian entries it touches (called once, when the model is built).
  virtual void Declare(Footprint& footprint) const = 0;

  /// Local residual: r has one value per declared row.
  virtual void Residual(const EvalPoint& at, std::span<double> r) const = 0;

  /// Adds the local residual into the global one: r[rows[k]] += local[k], k in declared order,
  /// where `rows` are its declared rows (the assembler's row map). The default evaluates
  /// Residual into a stack array and adds it; a kind that can add straight into r overrides it,
  /// bitwise the same sums (a load subtracts its wrenches in place: a − w = a + (−w) exactly).
  virtual void AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows, std::span<double> r) const;

  /// Local Jacobian ∂F/∂y + cj ∂F/∂y': jac has one value per declared entry (not called
  /// when none are declared).
  virtual void Jacobian(const EvalPoint& at, double cj, std::span<double> jac) const = 0;

  /// Adds the local Jacobian into the global values: values[scatter[k]] += local[k], k in
  /// declared order, where `scatter` is its slice of the assembler's scatter map (not called
  /// when it declares no entries). The default evaluates Jacobian into a stack array and adds
  /// it; a kind with many entries overrides it and adds each value as it is formed, bitwise
  /// the same sums.
  virtual void AddJacobian(const EvalPoint& at, double cj, std::span<const CscPattern::Index> scatter,
                           std::span<double> values) const;

  /// Adds the energy stored in it (an element's strain, a penalty spring's) [J] to u_j, term by
  /// term, so the model's total sums in one fixed order; most kinds store none.
  virtual void AddStoredEnergy(std::span<const double> /*y*/, double& /*u_j*/) const {}

  /// The segmented view of it, or null for an ordinary contribution (the assembler's one
  /// question about its kind; no dynamic_cast).
  [[nodiscard]] virtual const SegmentedContribution* AsSegmented() const { return nullptr; }
};

/// A contribution with K alternative footprints (segments); see "Segments" above. Its
/// ordinary Declare / Residual / Jacobian touch nothing: the assembler uses the segment calls.
class SegmentedContribution : public Contribution {
 public:
  /// Number of segments K ≥ 1 (fixed for the run).
  [[nodiscard]] virtual int SegmentCount() const = 0;
  /// The rows and entries of segment s ∈ [0, K) (called once per segment, when the model is built).
  virtual void DeclareSegment(int s, Footprint& footprint) const = 0;
  /// The segment that acts at this state, in [0, K), or −1 for none (then nothing is added).
  /// Must depend only on (t, y, y'), so the residual and the Jacobian at one point agree.
  [[nodiscard]] virtual int ActiveSegment(const EvalPoint& at) const = 0;
  /// Segment s's local residual and Jacobian, as Contribution::Residual / Jacobian.
  virtual void SegmentResidual(int s, const EvalPoint& at, std::span<double> r) const = 0;
  virtual void SegmentJacobian(int s, const EvalPoint& at, double cj, std::span<double> jac) const = 0;

  void Declare(Footprint& /*footprint*/) const final {}
  void Residual(const EvalPoint& /*at*/, std::span<double> /*r*/) const final {}
  void Jacobian(const EvalPoint& /*at*/, double /*cj*/, std::span<double> /*jac*/) const final {}
  [[nodiscard]] const SegmentedContribution* AsSegmented() const final { return this; }
};

}  // namespace shotdyn
