#pragma once
// BandOffsetDerivative: Δ ∂W/∂o_k of the wrench W a band puts on its two nodes with respect to
// one component of its centre's offset off the part's axis (`band.NAME.offset[0]`: y_L,
// `offset[1]`: z_L), a load that exists only inside the shifted copy of a sensitivity to the
// offset (models/sensitivity/tangent_models.h). The offset moves the band's material point
// (its place r = axis point + R_GL o and its velocity), so the contact law, the friction
// lever and the point's share of the wrench between the nodes all follow it, none of them
// affinely; when the band is the engraved rifling's band, the rifling coupling acts at the
// same point and moves with it. The point's offset o_L = (station lever, y, z) is affine in
// each component with ∂o_L/∂o_k = e_y or e_z (ShotMesh::PointAt, Attach), so the derivative is
// forward-mode AD with that one direction through the same code, BandContact::ComputeAt and
// RiflingCoupling::ComputeAt, at the state given; F is linear in the added load.
//
// Only the copy's residual is used (the secant (F_shifted − F)/Δ); its Jacobian is Load's
// default (differences of Evaluate), never asked for by the sensitivity residual.

#include <optional>
#include <string>

#include "models/contact/band_contact.h"
#include "models/loads/rifling_coupling.h"

namespace shotdyn {

class BandOffsetDerivative final : public Load {
 public:
  /// `component`: 0 for y_L, 1 for z_L. `rifling`: the rifling coupling at this band, if any.
  BandOffsetDerivative(BandContact band, std::optional<RiflingCoupling> rifling, int component, double step);
  [[nodiscard]] std::string Name() const override;
  [[nodiscard]] std::span<const int> Nodes() const override { return band_.Nodes(); }
  void Evaluate(double t, std::span<const NodeKinematics<double>> x, std::span<NodeWrench<double>> out) const override;

 private:
  BandContact band_;
  std::optional<RiflingCoupling> rifling_;
  int component_;
  double step_;
};

}  // namespace shotdyn
