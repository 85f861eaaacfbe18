#pragma once
// BandClearanceDerivative: Δ ∂W/∂c of a band's wrench W on its two nodes with respect to its
// clearance c, a load that exists only inside the shifted copy of a sensitivity to a band's
// clearance (models/sensitivity/tangent_models.h). The band law is not affine in c (c enters
// the smoothed contact ramps and, unless the band's radius is given, the band radius
// r_bore − c of the friction), so the copy is the base model plus this load: its residual is
// F + Δ ∂F/∂c, exactly (the derivative is forward-mode AD with one direction through the
// same law, BandForceLawAt, at the state given), and F is linear in the added load.
//
// Only the copy's residual is used (the secant (F_shifted − F)/Δ); its Jacobian is Load's
// default (differences of Evaluate), never asked for by the sensitivity residual.

#include <memory>
#include <string>

#include "models/contact/band_force_law.h"
#include "models/contact/bore.h"
#include "models/loads/load.h"

namespace shotdyn {

class BandClearanceDerivative final : public Load {
 public:
  /// `radius_follows`: the band radius is r_bore − c (no `radius` given for the band), so it
  /// moves with c (dr/dc = −1).
  BandClearanceDerivative(BandContactParams params, std::shared_ptr<const Bore> bore, double step, bool radius_follows);
  [[nodiscard]] std::string Name() const override { return "d(band '" + p_.name + "')/d(clearance)"; }
  [[nodiscard]] std::span<const int> Nodes() const override { return p_.point.nodes; }
  void Evaluate(double t, std::span<const NodeKinematics<double>> x, std::span<NodeWrench<double>> out) const override;

 private:
  BandContactParams p_;
  std::shared_ptr<const Bore> bore_;
  double step_;
  bool radius_follows_;
};

}  // namespace shotdyn
