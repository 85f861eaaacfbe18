#include "models/coupling/rifling_barrel_coupling.h"

#include <algorithm>
#include <stdexcept>

#include "models/coupling/action_reaction.h"
#include "models/coupling/moving_station.h"
#include "models/loads/smooth.h"

namespace shotdyn {

RiflingBarrelCoupling::RiflingBarrelCoupling(std::string band, const MaterialPoint& point, TwistLaw twist,
                                             double coefficient_n_m_s, double width_m, BeamPath barrel,
                                             std::array<int, 2> elements)
    : band_(std::move(band)), point_(point), twist_(twist), c_(coefficient_n_m_s),
      fade_m_(std::max(0.125 * width_m, 1e-6)), barrel_(std::move(barrel)) {
  const std::array<int, 2> range = barrel_.CheckedRange(elements, Name());
  first_ = range[0];
  last_ = range[1];
}

std::array<int, 4> RiflingBarrelCoupling::SegmentNodes(int s) const {
  const auto& e = barrel_.Nodes(first_ + s);
  return {point_.nodes[0], point_.nodes[1], e[0], e[1]};
}

int RiflingBarrelCoupling::ActiveSegment(const EvalPoint& at) const {
  // As BandBarrelContact: nothing beyond 40 fade lengths past the muzzle (the fade is e⁻⁴⁰).
  const BodyPoint<double> pt =
      MaterialPointKinematics<double>(point_, GatherNode(at.y, point_.nodes[0]), GatherNode(at.y, point_.nodes[1]));
  const double x = pt.r_G(0);
  if (x > barrel_.CurrentX_m(at.y, barrel_.ElementCount() - 1, 1) + 40.0 * fade_m_) return -1;
  return barrel_.FindElement(at.y, x, first_, last_) - first_;
}

template <class S>
S RiflingBarrelCoupling::Evaluate(int s, const std::array<NodeKinematics<S>, 4>& x,
                                  std::array<NodeWrench<S>, 4>& out) const {
  const int e = first_ + s;
  const BodyPoint<S> pt = MaterialPointKinematics<S>(point_, x[0], x[1]);
  const BeamStation<S> st = BeamStationAt<S>(x[2], x[3], pt.r_G(0));
  const auto& ref = barrel_.ReferenceX_m(e);
  const double ref_muzzle = barrel_.ReferenceX_m(barrel_.ElementCount() - 1)[1];
  // The muzzle's current x as BandBarrelContact takes it (this element's b node plus the
  // reference distance to the muzzle).
  const S muzzle_x = x[3].p_GN_G(0) + S(ref_muzzle - ref[1]);
  const S on = SmoothStep<S>(muzzle_x - pt.r_G(0), fade_m_);
  const S k = twist_.Rate<S>(S(ref[0]) + st.xi * (ref[1] - ref[0]));
  const Vec3<S> v_wall = st.v_G + st.w_G.cross(pt.r_G - st.r_G);
  const S slip = (pt.w_G(0) - st.w_G(0)) - k * (pt.v_G(0) - v_wall(0));
  const S torque = -c_ * slip * on;
  const Vec3<S> f(-torque * k, S(0), S(0)), m(torque, S(0), S(0));
  AddActionAndReaction<S>(point_, x, pt, st, f, m, out);
  return torque;
}

template <class S>
void RiflingBarrelCoupling::Compute(int s, double /*t*/, const std::array<NodeKinematics<S>, 4>& x,
                                    std::array<NodeWrench<S>, 4>& out) const {
  (void)Evaluate<S>(s, x, out);
}

double RiflingBarrelCoupling::Torque(double /*t*/, std::span<const double> y) const {
  const int s = ActiveSegment(EvalPoint{0.0, y, {}});
  if (s < 0) return 0.0;
  std::array<NodeKinematics<double>, 4> x;
  const auto nodes = SegmentNodes(s);
  for (size_t k = 0; k < 4; ++k) x[k] = GatherNode(y, nodes[k]);
  std::array<NodeWrench<double>, 4> w;
  return Evaluate<double>(s, x, w);
}

template void RiflingBarrelCoupling::Compute<double>(int, double, const std::array<NodeKinematics<double>, 4>&,
                                                     std::array<NodeWrench<double>, 4>&) const;
template void RiflingBarrelCoupling::Compute<RiflingBarrelCoupling::Ad>(
    int, double, const std::array<NodeKinematics<RiflingBarrelCoupling::Ad>, 4>&,
    std::array<NodeWrench<RiflingBarrelCoupling::Ad>, 4>&) const;

}  // namespace shotdyn
