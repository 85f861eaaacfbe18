#pragma once
// A material point of a part at any station, as a load sees it (docs/theory.md, "Loads
// between nodes"). On a flexible part the point is carried by the beam element under it:
// its axis point on the element's Hermite centreline at ξ, its frame the element's nlerp
// frame, plus an offset fixed in that frame (a band centre off the principal axis). On a
// rigid part (one node) it is the node plus a lever fixed in the node's axes. So a load's
// point moves continuously with its station, whatever the mesh, and sits exactly on a
// node when the station is a node's.
//
// Forces put at the point are shared between the two nodes by virtual work: with
// δr = δp_a + h₀₁ δc + (ĉ·δc) g + |c| (h₁₀ δθ_a × t_a + h₁₁ δθ_b × t_b) + δθ × arm,
// g = h₁₀ t_a + h₁₁ t_b and δθ = (1 − ξ) δθ_a + ξ δθ_b, a force f and couple m give
//   f_b = h₀₁ f + ĉ (g·f),  f_a = f − f_b,
//   m_a = |c| h₁₀ t_a × f + (1 − ξ)(arm × f + m),  m_b = |c| h₁₁ t_b × f + ξ (arm × f + m),
// whose sum is f and whose moment about any point is that of f at r plus m (exactly), and
// whose power Σ f_k·v_k + m_k·ω_k is f·v + m·ω of the point's velocity below (the energy
// audit's balance holds term by term).

#include <array>

#include "lib/math/rotation.h"
#include "models/beam/element_curve.h"
#include "models/loads/body_point.h"
#include "models/loads/load.h"

namespace shotdyn {

/// Where a material point sits on the mesh (built once by the model).
struct MaterialPoint {
  std::array<int, 2> nodes{0, 0};  ///< global nodes a, b of the element (a == b on a rigid part)
  double xi = 0.0;                 ///< position along the element, 0 at a, 1 at b
  bool on_element = false;         ///< false: a lever from node a (rigid part)
  Vec3<double> offset_L = Vec3<double>::Zero();  ///< from the axis point, in the point's frame [m]
};

/// The point's place and motion from the states of its two nodes, with the offset given
/// apart from mp's (O = S: a sensitivity differentiating in the offset,
/// models/sensitivity/band_offset_derivative.h).
template <class S, class O>
BodyPoint<S> MaterialPointKinematicsAt(const MaterialPoint& mp, const Vec3<O>& offset_L, const NodeKinematics<S>& a,
                                       const NodeKinematics<S>& b) {
  if (!mp.on_element) return PointOnNode<S, O>(a, offset_L);
  using std::sqrt;
  const Quat<S> qa = QuatNormalized<S>(a.q_GL), qb = QuatNormalized<S>(b.q_GL);
  const HermiteWeights h = ElementCurveWeights(mp.xi);
  const Vec3<S> c = b.p_GN_G - a.p_GN_G, c_dot = b.v_GN_G - a.v_GN_G;
  const S lc = sqrt(c.squaredNorm());
  const Mat3<S> ra = QuatToMatrix<S>(qa), rb = QuatToMatrix<S>(qb);
  const Vec3<S> ta = ra.col(0), tb = rb.col(0);
  const Vec3<S> wa = ra * a.w_GN_L, wb = rb * b.w_GN_L;
  const Vec3<S> g = ta * S(h.h10) + tb * S(h.h11);
  BodyPoint<S> pt;
  pt.R_GL = QuatToMatrix<S>(ElementCurveFrame<S>(mp.xi, qa, qb));
  pt.w_G = wa * S(1.0 - mp.xi) + wb * S(mp.xi);
  const Vec3<S> arm_G = pt.R_GL * offset_L.template cast<S>();
  pt.r_G = a.p_GN_G + c * S(h.h01) + g * lc + arm_G;
  pt.v_G = a.v_GN_G + c_dot * S(h.h01) + g * (c.dot(c_dot) / lc) +
           (wa.cross(ta) * S(h.h10) + wb.cross(tb) * S(h.h11)) * lc + pt.w_G.cross(arm_G);
  return pt;
}

/// The point's place and motion from the states of its two nodes.
template <class S>
BodyPoint<S> MaterialPointKinematics(const MaterialPoint& mp, const NodeKinematics<S>& a, const NodeKinematics<S>& b) {
  return MaterialPointKinematicsAt<S, double>(mp, mp.offset_L, a, b);
}

/// Adds a force f_G at the point and a couple m_G (both in G) to the wrenches of its nodes,
/// with the offset given apart from mp's (as MaterialPointKinematicsAt).
template <class S, class O>
void AddAtMaterialPointAt(std::array<NodeWrench<S>, 2>& out, const MaterialPoint& mp, const Vec3<O>& offset_L,
                          const NodeKinematics<S>& a, const NodeKinematics<S>& b, const BodyPoint<S>& pt,
                          const Vec3<S>& f_G, const Vec3<S>& m_G) {
  if (!mp.on_element) {
    AddAtPoint<S, O>(out[0], pt, offset_L, f_G, m_G);
    return;
  }
  using std::sqrt;
  const Quat<S> qa = QuatNormalized<S>(a.q_GL), qb = QuatNormalized<S>(b.q_GL);
  const HermiteWeights h = ElementCurveWeights(mp.xi);
  const Vec3<S> c = b.p_GN_G - a.p_GN_G;
  const S lc = sqrt(c.squaredNorm());
  const Mat3<S> ra = QuatToMatrix<S>(qa), rb = QuatToMatrix<S>(qb);
  const Vec3<S> ta = ra.col(0), tb = rb.col(0);
  const Vec3<S> g = ta * S(h.h10) + tb * S(h.h11);
  const Vec3<S> arm_G = pt.R_GL * offset_L.template cast<S>();
  const Vec3<S> f_b = f_G * S(h.h01) + c * (g.dot(f_G) / lc);
  const Vec3<S> couple = arm_G.cross(f_G) + m_G;
  const Vec3<S> m_a = ta.cross(f_G) * (lc * S(h.h10)) + couple * S(1.0 - mp.xi);
  const Vec3<S> m_b = tb.cross(f_G) * (lc * S(h.h11)) + couple * S(mp.xi);
  out[0].f_G += f_G - f_b;
  out[1].f_G += f_b;
  out[0].m_L += ra.transpose() * m_a;
  out[1].m_L += rb.transpose() * m_b;
}

/// Adds a force f_G at the point and a couple m_G (both in G) to the wrenches of its nodes.
template <class S>
void AddAtMaterialPoint(std::array<NodeWrench<S>, 2>& out, const MaterialPoint& mp, const NodeKinematics<S>& a,
                        const NodeKinematics<S>& b, const BodyPoint<S>& pt, const Vec3<S>& f_G, const Vec3<S>& m_G) {
  AddAtMaterialPointAt<S, double>(out, mp, mp.offset_L, a, b, pt, f_G, m_G);
}

}  // namespace shotdyn
