#include "models/sensitivity/started_tangent_system.h"

#include <stdexcept>

namespace shotdyn {

void InitialRateSensitivity(const ShotModel& base, double t0, std::span<const double> y0, std::span<const double> yp0,
                            std::span<const double> s0,
                            const std::function<void(std::span<const double>, std::span<double>)>& add_dfdp,
                            std::span<double> sp0) {
  const auto n = static_cast<size_t>(base.Size());
  std::fill(sp0.begin(), sp0.end(), 0.0);
  std::vector<double> d(n);
  if (!base.RateDiagonal(d)) return;
  std::vector<double> jac(static_cast<size_t>(base.JacobianPattern().NonZeros())), rhs(n, 0.0);
  add_dfdp(y0, rhs);
  if (base.Jacobian(t0, y0, yp0, 0.0, jac) != EvalStatus::kOk)
    throw std::invalid_argument("the Jacobian fails at the initial state");
  const CscPattern& pattern = base.JacobianPattern();
  const auto cols = pattern.ColumnPointers();
  const auto rows = pattern.RowIndices();
  for (size_t c = 0; c + 1 < cols.size(); ++c)
    for (auto k = cols[c]; k < cols[c + 1]; ++k)
      rhs[static_cast<size_t>(rows[static_cast<size_t>(k)])] += jac[static_cast<size_t>(k)] * s0[c];
  // The differential rows, as ShotModel::InitialState sets y'0 (the multipliers' stay 0).
  const size_t differential = static_cast<size_t>(kNodeStateSize * base.Mesh().StateNodeCount());
  for (size_t i = 0; i < differential; ++i) sp0[i] = -rhs[i] / d[i];
}

StartedTangentSystem::StartedTangentSystem(const ShotModel& base, TangentResidual residual, std::vector<double> s0,
                                           std::vector<double> sp0, double step, double t0)
    : base_(base), residual_(std::move(residual)), step_(step), t0_(t0), s0_(std::move(s0)), sp0_(std::move(sp0)) {
  const auto n = static_cast<size_t>(base_.Size());
  if (s0_.size() != n || sp0_.size() != n)
    throw std::logic_error("StartedTangentSystem: s0 or s'0 does not match the base");
}

void StartedTangentSystem::InitialState(double t0, std::span<double> y0, std::span<double> yp0) const {
  if (t0 != t0_) throw std::logic_error("StartedTangentSystem: its s0, s'0 are for another start time");
  base_.InitialState(t0, y0, yp0);
  for (size_t j = 0; j < y0.size(); ++j) {
    y0[j] += step_ * s0_[j];
    yp0[j] += step_ * sp0_[j];
  }
}

EvalStatus StartedTangentSystem::DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                                            std::span<double> r) const {
  return residual_(t, y, yp, r);
}

EvalStatus StartedTangentSystem::DoJacobian(double /*t*/, std::span<const double> /*y*/,
                                            std::span<const double> /*yp*/, double /*cj*/,
                                            std::span<double> /*values*/) const {
  return EvalStatus::kFatal;
}

std::unique_ptr<const DaeSystem> StartedTangentModel(const ShotModel& base, std::unique_ptr<const ShotModel> tangent,
                                                     std::vector<double> s0, double step, double t0) {
  const auto n = static_cast<size_t>(base.Size());
  if (tangent->Size() != base.Size() || s0.size() != n)
    throw std::logic_error("StartedTangentModel: the tangent model or s0 does not match the base");
  std::vector<double> y0(n), yp0(n), r_base(n), r_tangent(n), sp0(n, 0.0);
  base.InitialState(t0, y0, yp0);
  if (base.Residual(t0, y0, yp0, r_base) != EvalStatus::kOk ||
      tangent->Residual(t0, y0, yp0, r_tangent) != EvalStatus::kOk)
    throw std::invalid_argument("the residual fails at the initial state");
  // ∂F/∂p at y0: the tangent model's secant (exact: F is linear in its added load).
  InitialRateSensitivity(
      base, t0, y0, yp0, s0,
      [&](std::span<const double>, std::span<double> r) {
        for (size_t j = 0; j < n; ++j) r[j] += (r_tangent[j] - r_base[j]) / step;
      },
      sp0);
  std::shared_ptr<const ShotModel> model(std::move(tangent));
  return std::make_unique<const StartedTangentSystem>(
      base,
      [model](double t, std::span<const double> y, std::span<const double> yp, std::span<double> r) {
        return model->Residual(t, y, yp, r);
      },
      std::move(s0), std::move(sp0), step, t0);
}

}  // namespace shotdyn
