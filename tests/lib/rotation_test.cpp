// Quaternion and direction-cosine helpers against independent constructions:
// rotation matrices built from axis–angle (Rodrigues), orthonormality, the
// kinematic matrices Ξ and Ω against the Hamilton product, and AD-safe helpers.

#include "lib/math/rotation.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace shotdyn {
namespace {

// Rounding only: every construction below is a handful of products of O(1) numbers.
constexpr double kTol = 1e-13;

Vec3<double> RandomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

TEST(Rotation, MatrixMatchesRodrigues) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3<double> theta = RandomVector(rng, 1.5);
    const Mat3<double> r = QuatToMatrix<double>(QuatFromRotationVector(theta));
    const Mat3<double> rodrigues = Eigen::AngleAxisd(theta.norm(), theta.normalized()).toRotationMatrix();
    EXPECT_LT((r - rodrigues).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LT((r.transpose() * r - Mat3<double>::Identity()).cwiseAbs().maxCoeff(), kTol);
    EXPECT_NEAR(r.determinant(), 1.0, kTol);
  }
}

TEST(Rotation, MatrixOfNonUnitQuaternionUsesItsDirection) {
  const Quat<double> q = QuatFromRotationVector(Vec3<double>(0.3, -0.2, 0.9));
  EXPECT_LT((QuatToMatrix<double>(q) - QuatToMatrix<double>(Quat<double>(1.7 * q))).cwiseAbs().maxCoeff(), kTol);
}

TEST(Rotation, ProductComposesRotations) {
  std::mt19937 rng(2);
  const Quat<double> a = QuatFromRotationVector(RandomVector(rng, 1.0));
  const Quat<double> b = QuatFromRotationVector(RandomVector(rng, 1.0));
  const Mat3<double> ab = QuatToMatrix<double>(QuatMultiply<double>(a, b));
  EXPECT_LT((ab - QuatToMatrix<double>(a) * QuatToMatrix<double>(b)).cwiseAbs().maxCoeff(), kTol);
  const Quat<double> id = QuatMultiply<double>(a, QuatConjugate<double>(a));
  EXPECT_NEAR(id(0), 1.0, kTol);
  EXPECT_LT(id.tail<3>().norm(), kTol);
}

TEST(Rotation, FromMatrixRoundTrips) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Quat<double> q = QuatFromRotationVector(RandomVector(rng, 2.0));
    const Quat<double> back = QuatFromMatrix(QuatToMatrix<double>(q));
    EXPECT_LT(std::min((back - q).norm(), (back + q).norm()), 1e-12);  // q and −q are one rotation
  }
}

TEST(Rotation, TwoVectorRotationTakesAOntoB) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3<double> a = RandomVector(rng, 1.0).normalized(), b = RandomVector(rng, 1.0).normalized();
    const Quat<double> q = QuatFromTwoUnitVectors<double>(a, b);
    EXPECT_LT((QuatRotate<double>(q, a) - b).norm(), 1e-12);
    // Smallest rotation: its axis is perpendicular to both vectors.
    EXPECT_NEAR(q.tail<3>().dot(a), 0.0, 1e-12);
  }
}

TEST(Rotation, SmallAngleVectorApproximatesRotationVector) {
  const Vec3<double> theta(1e-3, -2e-3, 0.5e-3);
  const Vec3<double> v = QuatSmallAngleVector<double>(QuatFromRotationVector(theta));
  // 2 sin(φ/2) n = φ n (1 − φ²/24 + …): relative error φ²/24 ≈ 2.2e-7 at φ = 2.3e-3.
  EXPECT_LT((v - theta).norm() / theta.norm(), 3e-7);
  // Sign-independent: −q gives the same vector.
  const Vec3<double> w = QuatSmallAngleVector<double>(Quat<double>(-QuatFromRotationVector(theta)));
  EXPECT_LT((w - v).norm(), kTol);
}

TEST(Rotation, RateMatricesMatchHamiltonProduct) {
  std::mt19937 rng(5);
  const Quat<double> q = QuatFromRotationVector(RandomVector(rng, 1.0));
  const Vec3<double> w = RandomVector(rng, 3.0);
  const Quat<double> pure(0.0, w(0), w(1), w(2));
  const Quat<double> product = QuatMultiply<double>(q, pure);
  EXPECT_LT((QuatRateMatrix<double>(q) * w - product).norm(), kTol);
  EXPECT_LT((QuatRightPureMatrix<double>(w) * q - product).norm(), kTol);
  // ∂(Ξ(q)ᵀ g)/∂q is exact for this bilinear form: check on a finite step.
  const Quat<double> g(0.3, -1.0, 2.0, 0.7), dq(1e-3, 2e-3, -1e-3, 5e-4);
  const Vec3<double> lhs = QuatRateMatrix<double>(Quat<double>(q + dq)).transpose() * g -
                           QuatRateMatrix<double>(q).transpose() * g;
  EXPECT_LT((lhs - QuatRateMatrixTransposeJacobian<double>(g) * dq).norm(), kTol);
}

TEST(Rotation, BodyRateKinematicsRotatesAtOmega) {
  // Integrating q' = ½ Ξ(q) ω with constant body rate ω for time t gives q0 ⊗ exp(ω t).
  const Vec3<double> w(0.4, -1.1, 2.0);
  Quat<double> q(1, 0, 0, 0);
  const double dt = 1e-4;
  for (int i = 0; i < 10000; ++i) {  // RK4 to t = 1: error ~ (ω dt)^4 ≈ 1e-14 per step
    auto f = [&](const Quat<double>& x) { return Quat<double>(0.5 * QuatRateMatrix<double>(x) * w); };
    const Quat<double> k1 = f(q), k2 = f(q + 0.5 * dt * k1), k3 = f(q + 0.5 * dt * k2), k4 = f(q + dt * k3);
    q += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((q - QuatFromRotationVector(w)).norm(), 1e-10);
}

TEST(Rotation, SkewIsCrossProduct) {
  const Vec3<double> a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((Skew<double>(a) * b - a.cross(b)).norm(), kTol);
}

}  // namespace
}  // namespace shotdyn
