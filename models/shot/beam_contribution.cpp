#include "models/shot/beam_contribution.h"

#include "models/shot/state_access.h"

namespace shotdyn {

namespace off = node_offset;

BeamContribution::BeamContribution(std::string name, const BeamElementData& data, int node_a, int node_b, bool damped,
                                   bool rates_in_residual)
    : name_(std::move(name)), data_(data), a_(node_a), b_(node_b), damped_(damped), rates_in_residual_(rates_in_residual) {}

void BeamContribution::Declare(Footprint& f) const {
  // Rows [v_a, v_b, ω_a, ω_b] (the order of ElementLoads); columns [p_a, p_b, q_a, q_b]
  // (ElementState), then, when damped, [v_a, v_b, ω_a, ω_b] (ElementRates).
  std::vector<CscPattern::Index> rows, cols, rate_cols;
  for (int block : {off::kVelocity, off::kAngularVelocity})
    for (int n : {a_, b_}) {
      for (auto r : NodeRows(n, block, 3)) rows.push_back(r);
      for (auto c : NodeRows(n, block, 3)) rate_cols.push_back(c);
    }
  for (int n : {a_, b_})
    for (auto c : NodeRows(n, off::kPosition, 3)) cols.push_back(c);
  for (int n : {a_, b_})
    for (auto c : NodeRows(n, off::kOrientation, 4)) cols.push_back(c);
  for (auto r : rows) f.AddRow(r);
  f.AddBlock(rows, cols);
  if (damped_) f.AddBlock(rows, rate_cols);
}

ElementLoads BeamContribution::Loads(const EvalPoint& at) const {
  const ElementState ys = GatherElementState(at.y, a_, b_);
  const ElementRates rates = rates_in_residual_ ? GatherElementRates(at.y, a_, b_) : ElementRates::Zero();
  ElementLoads loads;
  ElementLoadsEval(data_, ys, rates, loads);
  return loads;
}

void BeamContribution::Residual(const EvalPoint& at, std::span<double> r) const {
  const ElementLoads loads = Loads(at);
  for (int i = 0; i < 12; ++i) r[static_cast<size_t>(i)] = -loads(i);
}

void BeamContribution::AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows,
                                   std::span<double> r) const {
  const ElementLoads loads = Loads(at);
  for (int i = 0; i < 12; ++i) r[static_cast<size_t>(rows[static_cast<size_t>(i)])] -= loads(i);  // = r + (−loads)
}

template <class Emit>
void BeamContribution::EmitJacobian(const EvalPoint& at, Emit&& emit) const {
  const ElementState ys = GatherElementState(at.y, a_, b_);
  const ElementRates rates = damped_ ? GatherElementRates(at.y, a_, b_) : ElementRates::Zero();
  ElementLoads loads;
  ElementLoadJacobian jy;
  ElementLoadRateJacobian jr;
  ElementLoadsAndJacobian(data_, ys, rates, loads, jy, jr);
  size_t k = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < kElementStateSize; ++j) emit(k++, -jy(i, j));
  if (damped_)
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) emit(k++, -jr(i, j));
}

void BeamContribution::Jacobian(const EvalPoint& at, double /*cj*/, std::span<double> jac) const {
  EmitJacobian(at, [&](size_t k, double v) { jac[k] = v; });
}

void BeamContribution::AddJacobian(const EvalPoint& at, double /*cj*/, std::span<const CscPattern::Index> scatter,
                                   std::span<double> values) const {
  EmitJacobian(at, [&](size_t k, double v) { values[static_cast<size_t>(scatter[k])] += v; });
}

void BeamContribution::AddStoredEnergy(std::span<const double> y, double& u_j) const {
  u_j += ElementStrainEnergy(data_, GatherElementState(y, a_, b_));
}

}  // namespace shotdyn
