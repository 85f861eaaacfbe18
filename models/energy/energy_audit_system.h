#pragma once
// EnergyAuditSystem: a shot's DAE with one work state appended per source of power, so that
// every solver integrates the works with its own error control (docs/theory.md §7.1):
//
//   W_k' − P_k(t, y) = 0,   W_k(t0) = 0,
//
// where P_k is the power of
//   - each load (bands, pressure, rifling, gravity, interfaces, user loads):
//     P = Σ_nodes f_G·v_G + m_L·ω_L of Load::Evaluate on the load's gathered node states;
//     loads built one per node or node pair (gravity, an interface, a distributed force) are
//     one term, named without the node: "gravity", "interface[0]" (LoadGroupName);
//   - the constraint multipliers (pins: λ v_k; spin drives: the torque λ about x_G, λ x_Lᵀ ω);
//   - damping: nodal −c_lin m |v|² − c_ang ωᵀ I ω, the elements' stiffness-proportional
//     damping (L(y, ẏ) − L(y, 0))·ẏ and the penalty pins' dampers −c v_k²;
//   - with a [barrel] (issue 14), every load on it, each a work: "barrel gravity", "recoil
//     system" (its spring, preload or table, buffer and roll key together: a work, not a
//     potential, so a table needs no integral), "breech pressure"; each bearing
//     ("bearing[i]": its spring and damper, on the barrel element now under it); each band on
//     the barrel ("band 'front' on the barrel"), whose power is that of the force on the shot
//     and of its reaction on the barrel together, Σ f_k·v_k + m_k·ω_k over the four nodes
//     (SegmentedWrench::Power), i.e. the force times the velocity of the shot relative to the
//     wall; with engraved rifling, likewise "rifling at band 'driving' on the barrel" (the
//     grooves' torque on the shot and its reaction on the barrel: −(J/τ) s² ≤ 0); and "barrel
//     damping" (the barrel's nodal and element damping, as the shot's);
// and, outside the balance (it is part of its band's work), the friction power of each band
// (its friction_power_W channel; on a barrel, against the moving wall), so the friction
// dissipation is reported on its own.
//
// The balance (EnergyBalance, models/energy/energy_balance.h) is then
//   KE + SE − KE0 − SE0 − Σ W_k = residual,
// with KE over the shot's and the barrel's nodes and SE = ShotModel::PotentialEnergy (the
// shot's and the barrel's elements and the penalty springs only: interfaces, bands, bearings,
// the recoil system and constant forces are loads and enter through their work).
//
// The Jacobian rows of the work states are exact: cj on the diagonal and −∂P_k/∂y from the
// load Jacobians (vᵀ ∂f/∂y + ωᵀ ∂m/∂y, plus f and m on the velocity columns), the element
// Jacobians, the multipliers and, for the segmented terms (bearings, bands on the barrel), the
// active segment's power by forward AD (its columns: the union over the segments, a pattern
// known in advance), except the friction rows, which have the diagonal only (the
// channel has no Jacobian; the row is linear in its own state and feeds nothing back, so
// Newton's update of it is exact once y has converged).
//
// The first model.Size() components are the model's, unchanged; the work states are
// ComponentKind::kEnergy (absolute tolerance SolverOptions::atol_energy_j) and take part in
// the solvers' error tests. The ODE form (cvode, arkode) exists whenever the model's does
// (the work rows have rate diagonal 1). Evaluation uses scratch buffers owned by the object:
// one object must not be evaluated from two threads at once.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "lib/dae/dae_system.h"
#include "lib/sparse/csc_pattern.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

class EnergyAuditSystem final : public DaeSystem {
 public:
  enum class TermKind { kLoad, kConstraints, kDamping, kFriction, kSegmented };
  /// The power of a segmented contribution at (t, y) (y the model's state) and, with `grad`
  /// (length Model().Size()), its gradient added into it.
  using PowerFunction = std::function<double(double t, std::span<const double> y, std::span<double> grad)>;
  struct Term {
    std::string name;       ///< e.g. "band 'front'", "constraints", "damping", "friction band 'front'"
    std::string column;     ///< CSV-safe name, e.g. "work_band_front_j"
    TermKind kind = TermKind::kLoad;
    std::vector<const Load*> loads;  ///< the loads (loads: a group, friction: one)
    int channel = -1;       ///< the load's friction_power_W channel (friction)
    bool barrel = false;    ///< damping: the barrel's (else the shot's)
    PowerFunction power;    ///< segmented terms, and the friction of a band on the barrel
  };

  /// `model` must outlive the system.
  explicit EnergyAuditSystem(const ShotModel& model);
  // The segmented terms' power functions refer to this object.
  EnergyAuditSystem(const EnergyAuditSystem&) = delete;
  EnergyAuditSystem& operator=(const EnergyAuditSystem&) = delete;

  [[nodiscard]] const ShotModel& Model() const { return model_; }
  /// The appended states, in order; state i of Terms() is component Model().Size() + i.
  [[nodiscard]] const std::vector<Term>& Terms() const { return terms_; }
  /// Whether term i enters the balance's Σ W (all but the friction shares of the bands).
  [[nodiscard]] bool InBalance(size_t i) const { return terms_[i].kind != TermKind::kFriction; }
  /// A load's name without the nodes it acts on: "gravity at rod.node[3]" → "gravity",
  /// "interface[0] penetrator.node[7] to sabot.element[0]" → "interface[0]"; others as they are.
  [[nodiscard]] static std::string LoadGroupName(const std::string& load_name);
  /// The powers P_k(t, y) [W]; y is the full state (model + work states), out has one per term.
  void Powers(double t, std::span<const double> y, std::span<double> out) const;

  // DaeSystem.
  [[nodiscard]] int Size() const override { return size_; }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return kinds_; }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return pattern_; }
  void InitialState(double t0, std::span<double> y0, std::span<double> yp0) const override;
  [[nodiscard]] std::string ComponentName(int i) const override;
  bool RateDiagonal(std::span<double> d) const override;

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override;
  EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values) const override;

 private:
  struct DampedElement {
    const BeamElementData* data;
    int node_a, node_b;
    bool barrel;
  };
  // Power of term i and, if grad is not empty, its gradient ∂P/∂y added into grad (length
  // Model().Size()).
  double TermPower(size_t i, double t, std::span<const double> y, std::span<double> grad) const;
  double LoadPower(const Load& load, double t, std::span<const double> y, std::span<double> grad) const;
  double ConstraintPower(std::span<const double> y, std::span<double> grad) const;
  double DampingPower(bool barrel, std::span<const double> y, std::span<double> grad) const;
  double FrictionPower(const Term& term, double t, std::span<const double> y) const;

  const ShotModel& model_;
  int inner_size_ = 0;
  int size_ = 0;
  std::vector<Term> terms_;
  std::vector<ComponentKind> kinds_;
  CscPattern pattern_;
  std::vector<ShotModel::SupportForce> supports_;
  std::vector<DampedElement> damped_elements_;
  std::vector<double> c_lin_, c_ang_;  // nodal damping per node [1/s]
  // Jacobian assembly: where each of the model's non-zeros goes, and each work row's
  // columns (model columns) with their positions.
  std::vector<CscPattern::Index> inner_to_outer_;
  std::vector<std::vector<std::pair<int, CscPattern::Index>>> row_entries_;
  std::vector<CscPattern::Index> diagonal_;
  mutable std::vector<double> inner_values_, grad_;
  mutable std::vector<double> channels_;
};

}  // namespace shotdyn
