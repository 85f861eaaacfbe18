#include "models/contact/band_contact.h"

#include "models/loads/parameter_dual.h"

namespace shotdyn {

BandContact::BandContact(BandContactParams params, std::shared_ptr<const Bore> bore)
    : p_(std::move(params)), bore_(std::move(bore)) {}

std::string BandContact::ChannelName(int i) const {
  static const char* kNames[] = {"normal_force_N", "penetration_m", "friction_torque_N_m", "friction_force_N",
                                 "friction_power_W"};
  return "band." + p_.name + "." + kNames[i];
}

template <class S, class O>
BandContact::Detail<S> BandContact::Evaluate(double t, const std::array<NodeKinematics<S>, 2>& x,
                                             const Vec3<O>& offset_L, std::array<NodeWrench<S>, 2>& out) const {
  const BodyPoint<S> pt = MaterialPointKinematicsAt<S, O>(p_.point, offset_L, x[0], x[1]);
  const double x0 = ValueOf(pt.r_G(0));
  const RigidBoreWall<S> wall{bore_->Centreline(t, x0), x0, bore_->MuzzleX_m()};
  const BandLawResult<S> law = BandForceLaw<S>(p_, pt, wall);
  out = {};
  AddAtMaterialPointAt<S, O>(out, p_.point, offset_L, x[0], x[1], pt, law.f_G, law.m_G);
  return {law.normal, law.penetration, law.torque, law.friction_force, law.friction_power};
}

template <class S>
void BandContact::Compute(double t, const std::array<NodeKinematics<S>, 2>& x, std::array<NodeWrench<S>, 2>& out) const {
  (void)Evaluate<S, double>(t, x, p_.point.offset_L, out);
}

template <class S>
void BandContact::ComputeAt(double t, const std::array<NodeKinematics<S>, 2>& x, const Vec3<S>& offset_L,
                            std::array<NodeWrench<S>, 2>& out) const {
  (void)Evaluate<S, S>(t, x, offset_L, out);
}

template void BandContact::Compute<double>(double, const std::array<NodeKinematics<double>, 2>&,
                                           std::array<NodeWrench<double>, 2>&) const;
template void BandContact::Compute<BandContact::Ad>(double, const std::array<NodeKinematics<BandContact::Ad>, 2>&,
                                                    std::array<NodeWrench<BandContact::Ad>, 2>&) const;
template void BandContact::ComputeAt<ParameterDual>(double, const std::array<NodeKinematics<ParameterDual>, 2>&,
                                                    const Vec3<ParameterDual>&,
                                                    std::array<NodeWrench<ParameterDual>, 2>&) const;

void BandContact::Channels(double t, std::span<const NodeKinematics<double>> x, std::span<double> out) const {
  std::array<NodeWrench<double>, 2> w;
  const Detail<double> d = Evaluate<double, double>(t, {x[0], x[1]}, p_.point.offset_L, w);
  out[0] = d.normal;
  out[1] = d.penetration;
  out[2] = d.torque;
  out[3] = d.friction_force;
  out[4] = d.friction_power;
}

}  // namespace shotdyn
