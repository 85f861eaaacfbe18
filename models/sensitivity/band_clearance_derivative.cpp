#include "models/sensitivity/band_clearance_derivative.h"

#include <array>

#include "models/loads/material_point.h"
#include "models/loads/parameter_dual.h"

namespace shotdyn {

BandClearanceDerivative::BandClearanceDerivative(BandContactParams params, std::shared_ptr<const Bore> bore,
                                                 double step, bool radius_follows)
    : p_(std::move(params)), bore_(std::move(bore)), step_(step), radius_follows_(radius_follows) {}

void BandClearanceDerivative::Evaluate(double t, std::span<const NodeKinematics<double>> x,
                                       std::span<NodeWrench<double>> out) const {
  // The state as constants; the one direction is c (and r = r_bore − c with it).
  const std::array<NodeKinematics<ParameterDual>, 2> xd = ConstantKinematics<2>(x);
  const BodyPoint<ParameterDual> pt = MaterialPointKinematics<ParameterDual>(p_.point, xd[0], xd[1]);
  const double x0 = ValueOf(pt.r_G(0));
  const RigidBoreWall<ParameterDual> wall{bore_->Centreline(t, x0), x0, bore_->MuzzleX_m()};
  const ParameterDual clearance = ParameterVariable(p_.clearance_m, 1.0);
  const ParameterDual radius = ParameterVariable(p_.radius_m, radius_follows_ ? -1.0 : 0.0);
  const BandLawResult<ParameterDual> law =
      BandForceLawAt<ParameterDual, ParameterDual>(p_, pt, wall, clearance, radius);
  std::array<NodeWrench<ParameterDual>, 2> w;
  AddAtMaterialPoint<ParameterDual>(w, p_.point, xd[0], xd[1], pt, law.f_G, law.m_G);
  ScaledDerivative<2>(w, step_, out);
}

}  // namespace shotdyn
