#include "models/loads/rifling_coupling.h"

#include <algorithm>

#include "models/loads/body_point.h"
#include "models/loads/smooth.h"

namespace shotdyn {

RiflingCoupling::RiflingCoupling(std::string band, int node, const Vec3<double>& offset_L, TwistLaw twist,
                                 double coefficient_n_m_s, double muzzle_x_m, double width_m)
    : band_(std::move(band)), node_{node}, offset_L_(offset_L), twist_(twist), c_(coefficient_n_m_s),
      muzzle_x_m_(muzzle_x_m), width_m_(width_m) {}

template <class S>
void RiflingCoupling::Compute(double /*t*/, const std::array<NodeKinematics<S>, 1>& x,
                              std::array<NodeWrench<S>, 1>& out) const {
  const BodyPoint<S> pt = PointOnNode<S>(x[0], offset_L_);
  const S k = twist_.Rate<S>(pt.r_G(0));
  const S on = SmoothStep<S>(S(muzzle_x_m_) - pt.r_G(0), std::max(0.125 * width_m_, 1e-6));
  const S slip = pt.w_G(0) - k * pt.v_G(0);
  const S torque = -c_ * slip * on;
  out[0] = NodeWrench<S>{};
  AddAtPoint<S>(out[0], pt, offset_L_, Vec3<S>(-torque * k, S(0), S(0)), Vec3<S>(torque, S(0), S(0)));
}

template void RiflingCoupling::Compute<double>(double, const std::array<NodeKinematics<double>, 1>&,
                                               std::array<NodeWrench<double>, 1>&) const;
template void RiflingCoupling::Compute<RiflingCoupling::Ad>(double,
                                                            const std::array<NodeKinematics<RiflingCoupling::Ad>, 1>&,
                                                            std::array<NodeWrench<RiflingCoupling::Ad>, 1>&) const;

void RiflingCoupling::Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const {
  std::array<NodeKinematics<double>, 1> xs{x[0]};
  std::array<NodeWrench<double>, 1> w;
  Compute<double>(t, xs, w);
  out[0] = (QuatToMatrix<double>(x[0].q_GL) * w[0].m_L)(0);
}

}  // namespace shotdyn
