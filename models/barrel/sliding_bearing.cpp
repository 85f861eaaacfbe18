#include "models/barrel/sliding_bearing.h"

#include <cmath>

#include "models/coupling/moving_station.h"
#include "models/loads/smooth.h"

namespace shotdyn {

template <class S>
void BearingOnElement::Compute(double /*t*/, const std::array<NodeKinematics<S>, 2>& x,
                               std::array<NodeWrench<S>, 2>& out) const {
  const BeamStation<S> st = BeamStationAt<S>(x[0], x[1], S(spec_.x_m));
  const S dy = st.r_G(1) - centre_(0), dz = st.r_G(2) - centre_(1);
  using std::sqrt;
  // |Δ| smoothed at 0 by a length far below the onset's width.
  const S e = sqrt(dy * dy + dz * dz + S(1e-6 * spec_.smoothing_m * spec_.smoothing_m));
  const Vec3<S> dir(S(0), dy / e, dz / e);
  const S gap = e - S(spec_.clearance_m);
  // Shifted to vanish at the centre: without clearance, the isotropic spring −k Δ there.
  double ramp0 = 0, slope0 = 0;
  SmoothRampValue(-spec_.clearance_m, spec_.smoothing_m, ramp0, slope0);
  const S pen = SmoothRamp<S>(gap, spec_.smoothing_m) - S(ramp0);
  using std::pow;
  S f = S(spec_.stiffness) * pen;
  if (spec_.exponent != 1.0) f = S(spec_.stiffness) * S(pow(pen, spec_.exponent));
  if (spec_.damping_n_s_m > 0.0)
    f += S(spec_.damping_n_s_m) * SmoothStep<S>(gap, spec_.smoothing_m) * (dir(1) * st.rate(0) + dir(2) * st.rate(1));
  out[0] = NodeWrench<S>{};
  out[1] = NodeWrench<S>{};
  AddAtBeamStation<S>(out, x[0], x[1], st, Vec3<S>(-f * dir), Vec3<S>::Zero());
}

template void BearingOnElement::Compute<double>(double, const std::array<NodeKinematics<double>, 2>&,
                                                std::array<NodeWrench<double>, 2>&) const;
template void BearingOnElement::Compute<BearingOnElement::Ad>(double, const std::array<NodeKinematics<BearingOnElement::Ad>, 2>&,
                                                              std::array<NodeWrench<BearingOnElement::Ad>, 2>&) const;

SlidingBearing::SlidingBearing(std::string name, const BeamPath& path, const BarrelBearingSpec& spec,
                               const Eigen::Vector2d& centre_yz_m, double max_stroke_m, double ahead_m)
    : name_(std::move(name)), path_(path), x_m_(spec.x_m) {
  // The barrel recoils rearward, so the material under the bearing comes from ahead of its
  // place at rest: reference stations x_b − ahead .. x_b + max_stroke.
  const std::array<int, 2> range = path_.ElementsMeeting(spec.x_m - ahead_m, spec.x_m + max_stroke_m);
  first_ = range[0];
  last_ = range[1];
  for (int e = first_; e <= last_; ++e) {
    const auto& n = path_.Nodes(e);
    segments_.push_back(std::make_unique<LoadContribution>(std::make_unique<BearingOnElement>(name_ + " on barrel element " + std::to_string(e), n[0], n[1],
                                                              spec, centre_yz_m)));
  }
}

int SlidingBearing::ElementUnder(std::span<const double> y) const { return path_.FindElement(y, x_m_, first_, last_); }

int SlidingBearing::ActiveSegment(const EvalPoint& at) const { return ElementUnder(at.y) - first_; }

Vec3<double> SlidingBearing::Force_G(double t, std::span<const double> y) const {
  const Load& load = segments_[static_cast<size_t>(ElementUnder(y) - first_)]->GetLoad();
  std::array<NodeKinematics<double>, 2> x;
  std::array<NodeWrench<double>, 2> w;
  GatherLoadNodes(load, y, x);
  load.Evaluate(t, x, w);
  return w[0].f_G + w[1].f_G;
}

}  // namespace shotdyn
