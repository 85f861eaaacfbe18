#pragma once
// The shifted system of AffineSensitivity (lib/dae/affine_sensitivity.h) for a key that
// moves the initial state as well as the residual (a bow, a seated band's offset): the
// residual F + Δ ∂F/∂p, started at the base's initial state plus Δ (s0, s'0). It is affine
// in Δ by construction, so its secant gives ∂F/∂p and s(0), s'(0) exactly.
//
// s'(0) follows from how ShotModel::InitialState sets y'0 on the differential rows,
// D y'0 = −F(t0, y0, 0) with D = ∂F/∂y' constant (RateDiagonal): differentiated in p,
//   D s'0 = −(∂F/∂y s0 + ∂F/∂p),
// with ∂F/∂y the model's exact Jacobian at cj = 0 (it does not depend on y' where ∂F/∂y' is
// D); the multipliers' s'0 stay 0, as their y'0 do.

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "lib/dae/dae_system.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

/// s'0 from s0 (above) at the base's initial state (y0, y'0); `add_dfdp(y0, r)` adds ∂F/∂p at
/// y0 to r. Without a constant ∂F/∂y' there is no closed form: s'0 is then 0, a guess for the
/// solver's initial-condition step. Throws std::invalid_argument when the Jacobian fails.
void InitialRateSensitivity(const ShotModel& base, double t0, std::span<const double> y0, std::span<const double> yp0,
                            std::span<const double> s0,
                            const std::function<void(std::span<const double>, std::span<double>)>& add_dfdp,
                            std::span<double> sp0);

/// r = F + Δ ∂F/∂p at (t, y, y').
using TangentResidual =
    std::function<EvalStatus(double t, std::span<const double> y, std::span<const double> yp, std::span<double> r)>;

class StartedTangentSystem final : public DaeSystem {
 public:
  /// `s0`, `sp0`: ∂y0/∂p and ∂y'0/∂p at t0; `step` = Δ. `base` must outlive this.
  StartedTangentSystem(const ShotModel& base, TangentResidual residual, std::vector<double> s0,
                       std::vector<double> sp0, double step, double t0);
  [[nodiscard]] int Size() const override { return base_.Size(); }
  [[nodiscard]] const std::vector<ComponentKind>& Kinds() const override { return base_.Kinds(); }
  [[nodiscard]] const CscPattern& JacobianPattern() const override { return base_.JacobianPattern(); }
  /// The base's at t0 plus Δ (s0, s'0) (at another t0 there is no s'0: it throws).
  void InitialState(double t0, std::span<double> y0, std::span<double> yp0) const override;
  bool RateDiagonal(std::span<double> d) const override { return base_.RateDiagonal(d); }

 protected:
  EvalStatus DoResidual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> r) const override;
  /// kFatal: it would need ∂²F/∂p∂y, and the sensitivity residual never asks for it (it
  /// uses the base's).
  EvalStatus DoJacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values) const override;

 private:
  const ShotModel& base_;
  TangentResidual residual_;
  double step_, t0_;
  std::vector<double> s0_, sp0_;
};

/// The started copy whose residual is a tangent model's (the base model plus Δ ∂W/∂p of the
/// loads the key moves, at `step` = Δ), with s'0 from s0 and that model's secant ∂F/∂p.
[[nodiscard]] std::unique_ptr<const DaeSystem> StartedTangentModel(const ShotModel& base,
                                                                   std::unique_ptr<const ShotModel> tangent,
                                                                   std::vector<double> s0, double step, double t0);

}  // namespace shotdyn
