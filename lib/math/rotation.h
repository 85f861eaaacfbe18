#pragma once
// Rotations as unit quaternions q = (w, x, y, z) stored as Eigen 4-vectors, and
// their direction-cosine matrices. Templated on the scalar so the element
// kernels can be differentiated by forward-mode AD (Eigen AutoDiffScalar).
//
// Convention: q_AB maps vectors expressed in B to A:  v_A = R(q_AB) v_B.  The
// node quaternion q_GL gives the paper's transfer matrix T_L (eq. 6):
// [GLOBAL] = T_L [LOCAL].

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products of double vectors

namespace shotdyn {

template <class S>
using Quat = Eigen::Matrix<S, 4, 1>;
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Hamilton product a ⊗ b.
template <class S>
Quat<S> QuatMultiply(const Quat<S>& a, const Quat<S>& b) {
  Quat<S> c;
  c(0) = a(0) * b(0) - a(1) * b(1) - a(2) * b(2) - a(3) * b(3);
  c(1) = a(0) * b(1) + a(1) * b(0) + a(2) * b(3) - a(3) * b(2);
  c(2) = a(0) * b(2) - a(1) * b(3) + a(2) * b(0) + a(3) * b(1);
  c(3) = a(0) * b(3) + a(1) * b(2) - a(2) * b(1) + a(3) * b(0);
  return c;
}

template <class S>
Quat<S> QuatConjugate(const Quat<S>& q) {
  return Quat<S>(q(0), -q(1), -q(2), -q(3));
}

template <class S>
Quat<S> QuatNormalized(const Quat<S>& q) {
  using std::sqrt;
  const S inv = S(1) / sqrt(q.squaredNorm());  // one division: cheaper under AD than four
  return q * inv;
}

/// First column of the direction-cosine matrix of a unit quaternion (its body x axis in
/// the parent frame); cheaper than the whole matrix under AD.
template <class S>
Vec3<S> QuatUnitXAxis(const Quat<S>& q) {
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  return Vec3<S>(S(1) - S(2) * (y * y + z * z), S(2) * (x * y + w * z), S(2) * (x * z - w * y));
}

/// Direction-cosine matrix of q, valid for non-unit q (uses q/|q|): R = T_L.
template <class S>
Mat3<S> QuatToMatrix(const Quat<S>& q_in) {
  const S n2 = q_in.squaredNorm();
  const S s = S(2) / n2;
  const S w = q_in(0), x = q_in(1), y = q_in(2), z = q_in(3);
  Mat3<S> r;
  r(0, 0) = S(1) - s * (y * y + z * z);
  r(0, 1) = s * (x * y - w * z);
  r(0, 2) = s * (x * z + w * y);
  r(1, 0) = s * (x * y + w * z);
  r(1, 1) = S(1) - s * (x * x + z * z);
  r(1, 2) = s * (y * z - w * x);
  r(2, 0) = s * (x * z - w * y);
  r(2, 1) = s * (y * z + w * x);
  r(2, 2) = S(1) - s * (x * x + y * y);
  return r;
}

/// Rotates v by unit q: R(q) v.
template <class S>
Vec3<S> QuatRotate(const Quat<S>& q, const Vec3<S>& v) {
  return QuatToMatrix(q) * v;
}

/// Unit quaternion of the rotation by |θ| about θ/|θ| (exponential map).
inline Quat<double> QuatFromRotationVector(const Vec3<double>& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return QuatNormalized<double>(Quat<double>(1.0, 0.5 * theta(0), 0.5 * theta(1), 0.5 * theta(2)));
  const Vec3<double> u = theta / a;
  const double s = std::sin(0.5 * a);
  return Quat<double>(std::cos(0.5 * a), s * u(0), s * u(1), s * u(2));
}

/// Unit quaternion from an orthonormal rotation matrix (Shepperd's method).
inline Quat<double> QuatFromMatrix(const Mat3<double>& r) {
  const double tr = r.trace();
  Quat<double> q;
  if (tr > r(0, 0) && tr > r(1, 1) && tr > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q << 0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));
    q << (r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2));
    q << (r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1));
    q << (r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s;
  }
  if (q(0) < 0) q = -q;
  return q;
}

/// Unit quaternion of the smallest rotation taking unit vector a onto unit vector b
/// (defined for a·b > −1): q ∝ (1 + a·b, a × b). Smooth, so safe under AD.
template <class S>
Quat<S> QuatFromTwoUnitVectors(const Vec3<S>& a, const Vec3<S>& b) {
  Quat<S> q(S(1) + a.dot(b), a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
  return QuatNormalized(q);
}

/// Rotation vector measure of a small rotation, 2 sign(w) v  = 2 sin(φ/2) n.
/// Agrees with the rotation vector φ n to O(φ³); exact invariance under rigid
/// motion is kept because it is applied only to relative rotations.
template <class S>
Vec3<S> QuatSmallAngleVector(const Quat<S>& q) {
  const S sgn = q(0) < S(0) ? S(-2) : S(2);
  return Vec3<S>(sgn * q(1), sgn * q(2), sgn * q(3));
}

/// Ξ(q) with q ⊗ (0, ω) = Ξ(q) ω, so q' = ½ Ξ(q) ω_L for the body rate ω_L.
template <class S>
Eigen::Matrix<S, 4, 3> QuatRateMatrix(const Quat<S>& q) {
  Eigen::Matrix<S, 4, 3> m;
  m << -q(1), -q(2), -q(3),
        q(0), -q(3),  q(2),
        q(3),  q(0), -q(1),
       -q(2),  q(1),  q(0);
  return m;
}

/// Ω(ω) with q ⊗ (0, ω) = Ω(ω) q, i.e. ∂(Ξ(q) ω)/∂q.
template <class S>
Eigen::Matrix<S, 4, 4> QuatRightPureMatrix(const Vec3<S>& w) {
  Eigen::Matrix<S, 4, 4> m;
  m << S(0), -w(0), -w(1), -w(2),
       w(0),  S(0),  w(2), -w(1),
       w(1), -w(2),  S(0),  w(0),
       w(2),  w(1), -w(0),  S(0);
  return m;
}

/// ∂(Ξ(q)ᵀ g)/∂q for a fixed 4-vector g (Ξᵀ g is bilinear in q and g).
template <class S>
Eigen::Matrix<S, 3, 4> QuatRateMatrixTransposeJacobian(const Quat<S>& g) {
  Eigen::Matrix<S, 3, 4> m;
  m << g(1), -g(0), -g(3),  g(2),
       g(2),  g(3), -g(0), -g(1),
       g(3), -g(2),  g(1), -g(0);
  return m;
}

/// Skew-symmetric cross-product matrix [a]×, [a]× b = a × b.
template <class S>
Mat3<S> Skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a(2), a(1), a(2), S(0), -a(0), -a(1), a(0), S(0);
  return m;
}

}  // namespace shotdyn
