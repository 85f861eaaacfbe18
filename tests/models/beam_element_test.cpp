// The co-rotational Timoshenko element: zero load in the stress-free (bowed)
// reference, invariance under rigid motion, loads = −gradient of the strain
// energy, small-displacement stiffness against closed-form beam results, and the
// exact Jacobian against finite differences.

#include "models/beam/beam_element.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/jacobian_check.h"

namespace shotdyn {
namespace {

// Steel, 10 mm solid rod, 0.1 m element.
constexpr double kE = 210e9, kG = 80.77e9, kL = 0.1;
const TubeSection kSection{0.01, 0.0};

struct Fixture {
  BeamElementData e;
  ElementState y0;
};

Quat<double> RandomQuat(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return QuatFromRotationVector(Vec3<double>(n(rng), n(rng), n(rng)));
}

// A bowed reference: B offset from the x axis and node axes tilted off the chord.
Fixture MakeFixture(double beta = 0.0) {
  std::mt19937 rng(7);
  const Vec3<double> pa(0.3, 0.001, -0.0005), pb(0.3 + kL, 0.0015, 0.0002);
  const Quat<double> qa = RandomQuat(rng, 0.02), qb = RandomQuat(rng, 0.02);
  Fixture f;
  f.e = MakeBeamElement(MakeElementStiffness(kSection, kE, kG, (pb - pa).norm()), beta, pa, pb, qa, qb);
  f.y0 << pa, pb, qa, qb;
  return f;
}

ElementState Perturbed(const ElementState& y0, std::mt19937& rng, double dx, double dth) {
  std::normal_distribution<double> n(0.0, 1.0);
  ElementState y = y0;
  for (int i = 0; i < 6; ++i) y(i) += dx * n(rng);
  for (int node = 0; node < 2; ++node) {
    const Quat<double> dq = QuatFromRotationVector(Vec3<double>(n(rng), n(rng), n(rng)) * dth);
    y.segment<4>(6 + 4 * node) = QuatMultiply<double>(y0.segment<4>(6 + 4 * node), dq);
  }
  return y;
}

ElementLoads Loads(const BeamElementData& e, const ElementState& y, const ElementRates& rates) {
  ElementLoads l;
  ElementLoadsEval(e, y, rates, l);
  return l;
}

TEST(BeamElement, ReferenceIsStressFree) {
  const Fixture f = MakeFixture();
  // Exact zero up to rounding of unit quaternion products: loads are ~EA/l·1e-16 m.
  EXPECT_LT(Loads(f.e, f.y0, ElementRates::Zero()).norm(), 1e-3);
  EXPECT_LT(ElementStrainEnergy(f.e, f.y0), 1e-20);
}

TEST(BeamElement, DeformationInvariantUnderRigidMotion) {
  const Fixture f = MakeFixture();
  std::mt19937 rng(3);
  const ElementState y = Perturbed(f.y0, rng, 1e-4, 1e-2);
  const auto d = ElementDeformation<double>(f.e, y);
  for (int trial = 0; trial < 5; ++trial) {
    const Quat<double> qr = RandomQuat(rng, 2.0);  // large rotations, up to a full turn
    const Mat3<double> r = QuatToMatrix<double>(qr);
    const Vec3<double> shift(1.0, -2.0, 0.5);
    ElementState ym;
    ym << r * y.segment<3>(0) + shift, r * y.segment<3>(3) + shift, QuatMultiply<double>(qr, y.segment<4>(6)),
        QuatMultiply<double>(qr, y.segment<4>(10));
    // Rounding only: deformations are O(1e-3), products of unit quaternions lose ~1e-15.
    EXPECT_LT((ElementDeformation<double>(f.e, ym) - d).norm(), 1e-12);
  }
}

TEST(BeamElement, LoadsAreMinusEnergyGradient) {
  const Fixture f = MakeFixture();
  std::mt19937 rng(11);
  const ElementState y = Perturbed(f.y0, rng, 1e-4, 5e-3);
  const ElementLoads loads = Loads(f.e, y, ElementRates::Zero());
  const double h = 1e-7;
  for (int i = 0; i < 6; ++i) {  // forces: −∂U/∂p
    ElementState yp = y, ym = y;
    yp(i) += h;
    ym(i) -= h;
    const double fd = -(ElementStrainEnergy(f.e, yp) - ElementStrainEnergy(f.e, ym)) / (2 * h);
    EXPECT_NEAR(loads(i), fd, 1e-6 * loads.head<6>().cwiseAbs().maxCoeff()) << "force " << i;
  }
  for (int node = 0; node < 2; ++node)  // moments: −∂U/∂ψ with q → q ⊗ exp(ψ/2), ψ in local axes
    for (int k = 0; k < 3; ++k) {
      Vec3<double> psi = Vec3<double>::Zero();
      psi(k) = h;
      ElementState yp = y, ym = y;
      yp.segment<4>(6 + 4 * node) = QuatMultiply<double>(y.segment<4>(6 + 4 * node), QuatFromRotationVector(psi));
      ym.segment<4>(6 + 4 * node) = QuatMultiply<double>(y.segment<4>(6 + 4 * node), QuatFromRotationVector(-psi));
      const double fd = -(ElementStrainEnergy(f.e, yp) - ElementStrainEnergy(f.e, ym)) / (2 * h);
      EXPECT_NEAR(loads(6 + 3 * node + k), fd, 1e-6 * loads.tail<6>().cwiseAbs().maxCoeff())
          << "moment node " << node << " axis " << k;
    }
}

// Straight element on the x axis, node axes = G: closed-form small-displacement
// stiffness of a Timoshenko beam (e.g. Przemieniecki, Theory of Matrix Structural Analysis, §5.6).
TEST(BeamElement, SmallDisplacementStiffnessMatchesClosedForm) {
  const Vec3<double> pa(0, 0, 0), pb(kL, 0, 0);
  const Quat<double> qi(1, 0, 0, 0);
  const ElementStiffness s = MakeElementStiffness(kSection, kE, kG, kL);
  const BeamElementData e = MakeBeamElement(s, 0.0, pa, pb, qi, qi);
  ElementState y0;
  y0 << pa, pb, qi, qi;
  const double area = kSection.Area_m2(), i = kSection.SecondMoment_m4(), kappa = kSection.ShearCoefficient(kE / (2 * kG) - 1);
  const double phi = 12 * kE * i / (kappa * kG * area * kL * kL);
  const double delta = 1e-7;  // small enough that geometric terms are ~delta/L relative
  // Axial stretch: F = EA δ / L.
  ElementState y = y0;
  y(3) += delta;
  EXPECT_NEAR(Loads(e, y, ElementRates::Zero())(3), -kE * area * delta / kL, 1e-5 * kE * area * delta / kL);
  // Transverse offset of B with both ends' rotations held: F = 12 EI δ / (L³ (1+Φ)).
  y = y0;
  y(4) += delta;
  const double f_shear = 12 * kE * i * delta / (kL * kL * kL * (1 + phi));
  EXPECT_NEAR(Loads(e, y, ElementRates::Zero())(4), -f_shear, 1e-5 * f_shear);
  // Rotation θ of B about z with positions held: M_B = (4+Φ) EI θ / (L (1+Φ)), M_A = (2−Φ) EI θ / (L (1+Φ)).
  y = y0;
  y.segment<4>(10) = QuatFromRotationVector(Vec3<double>(0, 0, delta));
  const ElementLoads l = Loads(e, y, ElementRates::Zero());
  const double c = kE * i * delta / (kL * (1 + phi));
  EXPECT_NEAR(l(11), -(4 + phi) * c, 1e-5 * c);
  EXPECT_NEAR(l(8), -(2 - phi) * c, 1e-5 * c);
  // Twist of B about x: M = G J θ / L.
  y = y0;
  y.segment<4>(10) = QuatFromRotationVector(Vec3<double>(delta, 0, 0));
  const double mt = kG * kSection.PolarMoment_m4() * delta / kL;
  EXPECT_NEAR(Loads(e, y, ElementRates::Zero())(9), -mt, 1e-5 * mt);
}

// An axial force N turning with the chord: the transverse load of a rigidly
// rotated, stretched element is the string (P-δ) term N sin α.
TEST(BeamElement, AxialForceTurnsWithTheChord) {
  const Vec3<double> pa(0, 0, 0), pb(kL, 0, 0);
  const Quat<double> qi(1, 0, 0, 0);
  const BeamElementData e = MakeBeamElement(MakeElementStiffness(kSection, kE, kG, kL), 0.0, pa, pb, qi, qi);
  const double strain = 1e-4, alpha = 0.2;
  const Quat<double> qr = QuatFromRotationVector(Vec3<double>(0, 0, alpha));
  const Mat3<double> r = QuatToMatrix<double>(qr);
  ElementState y;
  y << pa, r * (pb * (1 + strain)), qr, qr;
  const ElementLoads l = Loads(e, y, ElementRates::Zero());
  const double n = kE * kSection.Area_m2() * strain;
  EXPECT_NEAR(l(4), -n * std::sin(alpha), 1e-9 * n);  // rounding only
  EXPECT_NEAR(l(3), -n * std::cos(alpha), 1e-9 * n);
}

class BeamElementJacobian : public ::testing::TestWithParam<double> {};

TEST_P(BeamElementJacobian, MatchesFiniteDifferences) {
  const double beta = GetParam();
  const Fixture f = MakeFixture(beta);
  std::mt19937 rng(5);
  const ElementState y = Perturbed(f.y0, rng, 2e-4, 1e-2);
  ElementRates rates;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 12; ++i) rates(i) = (i < 6 ? 0.5 : 20.0) * n(rng);
  ElementLoads loads;
  ElementLoadJacobian jy;
  ElementLoadRateJacobian jr = ElementLoadRateJacobian::Zero();
  ElementLoadsAndJacobian(f.e, y, rates, loads, jy, jr);
  EXPECT_LT((loads - Loads(f.e, y, rates)).norm(), 1e-9 * loads.norm());
  // Central differences with h ~ 1e-6 are accurate to ~1e-8 relative for these smooth
  // functions; 1e-6 of the Jacobian's scale leaves margin while catching a wrong term
  // (the geometric and Ξ-derivative terms are 1e-3..1e-1 of the scale).
  auto f_state = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out = Loads(f.e, ElementState(x), rates);
  };
  EXPECT_TRUE(shotdyn::testing::CheckJacobian(f_state, y, jy, 1e-6, 1e-7));
  if (beta > 0) {
    auto f_rates = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
      out = Loads(f.e, y, ElementRates(x));
    };
    EXPECT_TRUE(shotdyn::testing::CheckJacobian(f_rates, rates, jr, 1e-6));
  }
}

// The two exact Jacobian paths (forward-over-reverse for undamped elements, nested
// forward AD as reference) agree to rounding.
TEST(BeamElement, ForwardOverReverseMatchesNestedAd) {
  const Fixture f = MakeFixture(0.0);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const ElementState y = Perturbed(f.y0, rng, 5e-4, 3e-2);
    ElementLoads l1, l2;
    ElementLoadJacobian j1, j2;
    ElementLoadRateJacobian r1, r2;
    ElementLoadsAndJacobian(f.e, y, ElementRates::Zero(), l1, j1, r1);
    ElementLoadsAndJacobianNested(f.e, y, ElementRates::Zero(), l2, j2, r2);
    // Same arithmetic reordered: agreement to ~1e-12 of the largest entry (axial EA/l ≈ 1.6e8).
    EXPECT_LT((l1 - l2).cwiseAbs().maxCoeff(), 1e-12 * l2.cwiseAbs().maxCoeff() + 1e-9);
    EXPECT_LT((j1 - j2).cwiseAbs().maxCoeff(), 1e-11 * j2.cwiseAbs().maxCoeff());
  }
}

// Damped residual: the dual-number deformation rate and the reverse sweep of K (d + β ḋ)
// give the loads that the nested-AD reference computes from the full B, at random rates.
TEST(BeamElement, DampedLoadsMatchNestedAd) {
  const Fixture f = MakeFixture(1e-4);
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const ElementState y = Perturbed(f.y0, rng, 5e-4, 3e-2);
    ElementRates rates;
    for (int k = 0; k < 12; ++k) rates(k) = (k < 6 ? 0.5 : 20.0) * n(rng);
    ElementLoads l1, l2;
    ElementLoadJacobian j2;
    ElementLoadRateJacobian r2;
    ElementLoadsEval(f.e, y, rates, l1);
    ElementLoadsAndJacobianNested(f.e, y, rates, l2, j2, r2);
    // Same quantities by reordered arithmetic: agreement to ~1e-12 of the largest load.
    EXPECT_LT((l1 - l2).cwiseAbs().maxCoeff(), 1e-12 * l2.cwiseAbs().maxCoeff() + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Damping, BeamElementJacobian, ::testing::Values(0.0, 1e-4));

}  // namespace
}  // namespace shotdyn
