#pragma once
// The deformed centreline of one beam element as a load sees it between the element's two
// nodes: the cubic Hermite curve through the nodes with end tangents along their x_L axes
// scaled by the chord length, and a frame interpolated by nlerp of the nodes' unit
// quaternions (docs/theory.md, "Loads between nodes"). Templated on the scalar so a load
// differentiates it by AD. Used by the part-interface links (a point of the outer part) and
// by every load that acts at a station between two nodes (bands, rifling).

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "lib/math/rotation.h"

namespace shotdyn {

/// The double value of a scalar, through any nesting of AutoDiffScalar (branch decisions).
inline double ScalarValue(double x) { return x; }
template <class D>
double ScalarValue(const Eigen::AutoDiffScalar<D>& x) {
  return ScalarValue(x.value());
}

/// Hermite shape coefficients at ξ ∈ [0, 1]: p(ξ) − p_a = h₀₁ c + |c| (h₁₀ t_a + h₁₁ t_b).
struct HermiteWeights {
  double h01, h10, h11;
};
inline HermiteWeights ElementCurveWeights(double xi) {
  const double x2 = xi * xi, x3 = x2 * xi;
  return {3 * x2 - 2 * x3, x3 - 2 * x2 + xi, x3 - x2};
}

/// The centreline point at ξ relative to node a, with c = p_b − p_a the chord:
///   p(ξ) − p_a = h₀₁ c + |c| (h₁₀ t_a + h₁₁ t_b),
/// the beam element's own cubic shape (exactly linear when t_a = t_b = ĉ).
template <class T>
Vec3<T> ElementCurvePoint(double xi, const Vec3<T>& c, const Quat<T>& qa_unit, const Quat<T>& qb_unit) {
  using std::sqrt;
  const HermiteWeights h = ElementCurveWeights(xi);
  const T lc = sqrt(c.squaredNorm());
  return c * T(h.h01) + (QuatUnitXAxis<T>(qa_unit) * T(h.h10) + QuatUnitXAxis<T>(qb_unit) * T(h.h11)) * lc;
}

/// The frame at ξ: q(ξ) = nlerp(q_a, q_b; ξ) of the unit quaternions, q_b's sign aligned.
/// nlerp commutes with a rigid rotation Q ⊗ (·), so the frame turns with the element.
template <class T>
Quat<T> ElementCurveFrame(double xi, const Quat<T>& qa_unit, Quat<T> qb_unit) {
  if (ScalarValue(qa_unit.dot(qb_unit)) < 0.0) qb_unit = -qb_unit;  // q and −q are one rotation: the short way
  return QuatNormalized<T>(qa_unit * T(1.0 - xi) + qb_unit * T(xi));
}

}  // namespace shotdyn
