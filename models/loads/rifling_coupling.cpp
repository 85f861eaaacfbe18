#include "models/loads/rifling_coupling.h"

#include <algorithm>

#include "models/loads/body_point.h"
#include "models/loads/parameter_dual.h"
#include "models/loads/smooth.h"

namespace shotdyn {

RiflingCoupling::RiflingCoupling(std::string band, const MaterialPoint& point, TwistLaw twist,
                                 double coefficient_n_m_s, double muzzle_x_m, double width_m)
    : band_(std::move(band)), point_(point), twist_(twist), c_(coefficient_n_m_s),
      muzzle_x_m_(muzzle_x_m), width_m_(width_m) {}

template <class S>
S RiflingCoupling::Torque(const BodyPoint<S>& pt, const S& k) const {
  const S on = SmoothStep<S>(S(muzzle_x_m_) - pt.r_G(0), std::max(0.125 * width_m_, 1e-6));
  return -c_ * (pt.w_G(0) - k * pt.v_G(0)) * on;  // T = −(J/τ) s, slip s = ω_x − k(x) v_x
}

template <class S, class O>
void RiflingCoupling::ComputeWith(const std::array<NodeKinematics<S>, 2>& x, const Vec3<O>& offset_L,
                                  std::array<NodeWrench<S>, 2>& out) const {
  const BodyPoint<S> pt = MaterialPointKinematicsAt<S, O>(point_, offset_L, x[0], x[1]);
  const S k = twist_.Rate<S>(pt.r_G(0));
  const S torque = Torque<S>(pt, k);
  out = {};
  AddAtMaterialPointAt<S, O>(out, point_, offset_L, x[0], x[1], pt, Vec3<S>(-torque * k, S(0), S(0)),
                             Vec3<S>(torque, S(0), S(0)));
}

template <class S>
void RiflingCoupling::Compute(double /*t*/, const std::array<NodeKinematics<S>, 2>& x,
                              std::array<NodeWrench<S>, 2>& out) const {
  ComputeWith<S, double>(x, point_.offset_L, out);
}

template <class S>
void RiflingCoupling::ComputeAt(double /*t*/, const std::array<NodeKinematics<S>, 2>& x, const Vec3<S>& offset_L,
                                std::array<NodeWrench<S>, 2>& out) const {
  ComputeWith<S, S>(x, offset_L, out);
}

template void RiflingCoupling::Compute<double>(double, const std::array<NodeKinematics<double>, 2>&,
                                               std::array<NodeWrench<double>, 2>&) const;
template void RiflingCoupling::Compute<RiflingCoupling::Ad>(double,
                                                            const std::array<NodeKinematics<RiflingCoupling::Ad>, 2>&,
                                                            std::array<NodeWrench<RiflingCoupling::Ad>, 2>&) const;
template void RiflingCoupling::ComputeAt<ParameterDual>(double, const std::array<NodeKinematics<ParameterDual>, 2>&,
                                                        const Vec3<ParameterDual>&,
                                                        std::array<NodeWrench<ParameterDual>, 2>&) const;

void RiflingCoupling::Channels(double /*t*/, std::span<const NodeKinematics<double>> x, std::span<double> out) const {
  const std::array<NodeKinematics<double>, 2> xs{x[0], x[1]};
  const BodyPoint<double> pt = MaterialPointKinematics<double>(point_, xs[0], xs[1]);
  out[0] = Torque<double>(pt, twist_.Rate<double>(pt.r_G(0)));
}

}  // namespace shotdyn
