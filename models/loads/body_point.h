#pragma once
// A material point carried by a node: the node's position plus an offset fixed in its
// local axes L (a band centre off the principal axis, a station of a rigid body).
// Templated for AD; used by every load that acts away from the node itself.

#include "lib/math/rotation.h"
#include "models/loads/load.h"

namespace shotdyn {

template <class S>
struct BodyPoint {
  Mat3<S> R_GL;   ///< the node's direction-cosine matrix, L → G
  Vec3<S> r_G;    ///< position of the point [m]
  Vec3<S> v_G;    ///< velocity of the point [m/s]
  Vec3<S> w_G;    ///< angular velocity of the node in G [rad/s]
};

// The offset's scalar O is double for a fixed offset, or S itself where a sensitivity
// differentiates in the offset (models/sensitivity/band_offset_derivative.h).
template <class S, class O = double>
BodyPoint<S> PointOnNode(const NodeKinematics<S>& x, const Vec3<O>& offset_L) {
  BodyPoint<S> pt;
  pt.R_GL = QuatToMatrix<S>(x.q_GL);
  const Vec3<S> arm_G = pt.R_GL * offset_L.template cast<S>();
  pt.w_G = pt.R_GL * x.w_GN_L;
  pt.r_G = x.p_GN_G + arm_G;
  pt.v_G = x.v_GN_G + pt.w_G.cross(arm_G);
  return pt;
}

/// Adds a force f_G acting at the point and a couple m_G (both in G) to the node's wrench:
/// the moment about the node is offset × f, expressed in L.
template <class S, class O = double>
void AddAtPoint(NodeWrench<S>& w, const BodyPoint<S>& pt, const Vec3<O>& offset_L, const Vec3<S>& f_G,
                const Vec3<S>& m_G) {
  const Mat3<S> rt = pt.R_GL.transpose();
  const Vec3<S> f_L = rt * f_G;
  w.f_G += f_G;
  w.m_L += offset_L.template cast<S>().cross(f_L) + rt * m_G;
}

}  // namespace shotdyn
