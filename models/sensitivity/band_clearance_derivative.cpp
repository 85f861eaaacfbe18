#include "models/sensitivity/band_clearance_derivative.h"

#include <array>

#include <unsupported/Eigen/AutoDiff>

#include "models/loads/material_point.h"

namespace shotdyn {
namespace {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

Dual Constant(double v) { return Dual(v, Eigen::Matrix<double, 1, 1>::Zero()); }

double Derivative(const Dual& v) { return v.derivatives().size() == 0 ? 0.0 : v.derivatives()(0); }

}  // namespace

BandClearanceDerivative::BandClearanceDerivative(BandContactParams params, std::shared_ptr<const Bore> bore,
                                                 double step, bool radius_follows)
    : p_(std::move(params)), bore_(std::move(bore)), step_(step), radius_follows_(radius_follows) {}

void BandClearanceDerivative::Evaluate(double t, std::span<const NodeKinematics<double>> x,
                                       std::span<NodeWrench<double>> out) const {
  // The state as constants; the one direction is c (and r = r_bore − c with it).
  std::array<NodeKinematics<Dual>, 2> xd;
  for (size_t n = 0; n < 2; ++n) {
    for (int k = 0; k < 3; ++k) {
      xd[n].p_GN_G(k) = Constant(x[n].p_GN_G(k));
      xd[n].v_GN_G(k) = Constant(x[n].v_GN_G(k));
      xd[n].w_GN_L(k) = Constant(x[n].w_GN_L(k));
    }
    for (int k = 0; k < 4; ++k) xd[n].q_GL(k) = Constant(x[n].q_GL(k));
  }
  const BodyPoint<Dual> pt = MaterialPointKinematics<Dual>(p_.point, xd[0], xd[1]);
  const double x0 = ValueOf(pt.r_G(0));
  const RigidBoreWall<Dual> wall{bore_->Centreline(t, x0), x0, bore_->MuzzleX_m()};
  const Dual clearance(p_.clearance_m, Eigen::Matrix<double, 1, 1>::Constant(1.0));
  const Dual radius(p_.radius_m, Eigen::Matrix<double, 1, 1>::Constant(radius_follows_ ? -1.0 : 0.0));
  const BandLawResult<Dual> law = BandForceLawAt<Dual, Dual>(p_, pt, wall, clearance, radius);
  std::array<NodeWrench<Dual>, 2> w;
  AddAtMaterialPoint<Dual>(w, p_.point, xd[0], xd[1], pt, law.f_G, law.m_G);
  for (size_t n = 0; n < 2; ++n)
    for (int k = 0; k < 3; ++k) {
      out[n].f_G(k) = step_ * Derivative(w[n].f_G(k));
      out[n].m_L(k) = step_ * Derivative(w[n].m_L(k));
    }
}

}  // namespace shotdyn
