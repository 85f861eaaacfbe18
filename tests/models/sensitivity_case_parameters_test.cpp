// Exact parameter derivatives ∂F/∂p of the shot model for case keys (models/sensitivity/
// case_parameters.h, lib/dae/affine_sensitivity.h): each checked against a central finite
// difference of the residual, as every Jacobian piece of the model is; the sensitivity
// residual's state part (∂F/∂y) s + (∂F/∂y') s' against a directional difference; keys the
// residual is not affine in refused with the key named; and the IDAS forward sensitivity of
// the steady whirl radius of a bowed rod driven below its critical speed against the
// analytic derivative.

#include "models/sensitivity/case_parameters.h"
#include "models/sensitivity/bow_tangent.h"
#include "models/sensitivity/tangent_models.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <numbers>
#include <utility>
#include <sstream>

#include <gtest/gtest.h>

#include "lib/io/case_input.h"
#include "lib/io/input_error.h"
#include "solvers/ida/ida_solver.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

std::string WhirlCaseText() {
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/cases/whirl_rod_driven.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The driven whirl rod, coarse, as the text a run takes (overrides applied).
std::string CoarseWhirl(const std::vector<CaseOverride>& extra = {}) {
  std::vector<CaseOverride> o = {{"part.rod.elements", "10"}, {"output.nodes", "[0, 5, 10]"},
                                 {"output.snapshot_times", "[]"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return ApplyOverridesToText(WhirlCaseText(), "whirl_rod_driven.toml", o);
}

std::string CaseText(const char* file, const std::vector<CaseOverride>& o) {
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/cases/" + file);
  std::stringstream s;
  s << in.rdbuf();
  return ApplyOverridesToText(s.str(), file, o);
}

/// The fired rounds, coarse: the rifled 30 mm round (driving band engraved in a progressive
/// rifling, bourrelet, pressure) and the two-piece APFSDS round (sabot–penetrator interface,
/// obturator with seat force and tilt, front band).
std::string CoarseRifled() { return CaseText("rifled_30mm.toml", {{"part.projectile.elements", "6"}}); }
std::string CoarseApfsds() {
  return CaseText("apfsds_120mm.toml", {{"part.penetrator.elements", "8"}, {"part.sabot.elements", "4"}});
}

ShotModel ModelOf(const std::string& text, const std::vector<CaseOverride>& o = {}) {
  return ShotModel(ReadCaseInputString(text, "whirl", SolverNames(), o).spec);
}

std::string Full(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// A state away from the stress-free one: the initial state with every component moved
/// by a deterministic amount of the size of its unit.
void DisturbedState(const ShotModel& m, std::vector<double>& y, std::vector<double>& yp) {
  y.assign(static_cast<size_t>(m.Size()), 0.0);
  yp.assign(y.size(), 0.0);
  m.InitialState(0.0, y, yp);
  for (size_t j = 0; j < y.size(); ++j) {
    y[j] += 2e-4 * std::cos(0.37 * static_cast<double>(j));
    yp[j] += 0.3 * std::sin(0.91 * static_cast<double>(j));
  }
}

/// The sensitivity's ∂F/∂p (its parameter 0, `key` at value p) at (t, y, y') against the
/// central difference of the residuals of the case with the key at p ± h.
struct ResidualDifference {
  double scale = 0.0;  ///< largest |difference quotient|
  double worst = 0.0;  ///< largest |exact − difference quotient|
  double size = 0.0;   ///< largest |F(p + h)|, for the rounding bound
};

void CompareWithResidualDifference(const AffineSensitivity& sens, const std::string& text, const std::string& key,
                                   double p, double h, double t, const std::vector<double>& y,
                                   const std::vector<double>& yp, ResidualDifference& d) {
  std::vector<double> exact(y.size()), rp(y.size()), rm(y.size());
  ASSERT_EQ(sens.ParameterDerivative(0, t, y, yp, exact), EvalStatus::kOk);
  ASSERT_EQ(ModelOf(text, {{key, Full(p + h)}}).Residual(t, y, yp, rp), EvalStatus::kOk);
  ASSERT_EQ(ModelOf(text, {{key, Full(p - h)}}).Residual(t, y, yp, rm), EvalStatus::kOk);
  for (size_t j = 0; j < y.size(); ++j) {
    const double fd = (rp[j] - rm[j]) / (2.0 * h);
    d.scale = std::max(d.scale, std::abs(fd));
    d.size = std::max(d.size, std::abs(rp[j]));
    d.worst = std::max(d.worst, std::abs(exact[j] - fd));
  }
}

class ParameterDerivative : public ::testing::TestWithParam<const char*> {};

TEST_P(ParameterDerivative, MatchesCentralDifferenceOfResidual) {
  const std::string key = GetParam();
  const std::string text = CoarseWhirl({{"part.rod.damping.nodal_linear", "5.0"},
                                        {"part.rod.damping.stiffness_proportional", "1e-5"}});
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, "whirl", SolverNames(), {key}, 0.0);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const double p = NumberAtKey(text, "whirl", key), h = 1e-4 * p;
  ResidualDifference d;
  ASSERT_NO_FATAL_FAILURE(CompareWithResidualDifference(*sens, text, key, p, h, 0.3, y, yp, d));
  const double scale = d.scale, worst = d.worst, size = d.size;
  ASSERT_GT(scale, 0.0) << key << " does not enter the residual at the disturbed state";
  // The central difference of an affine function has no truncation error; what is left is
  // rounding of both quotients, |F| eps / h (difference) and |F| eps / (p/4) (the exact
  // secant), with a factor 16 for the sums inside F. A wrong derivative is off by O(scale).
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * size * (1.0 / h + 4.0 / p);
  EXPECT_LT(worst, 1e-9 * scale + rounding) << key;
  EXPECT_LT(rounding, 1e-3 * scale) << key << ": the check would be too weak";
}

INSTANTIATE_TEST_SUITE_P(CaseKeys, ParameterDerivative,
                         ::testing::Values("part.rod.material.E", "part.rod.material.rho",
                                           "part.rod.damping.nodal_linear"));

struct FiredKey {
  const char* round;  // "rifled" or "apfsds"
  const char* key;
};

class FiredParameterDerivative : public ::testing::TestWithParam<FiredKey> {};

// The band, friction, tilt, interface and pressure keys the residual is affine in: accepted by
// the affinity check, and ∂F/∂p (the secant of the shifted models) against a central
// difference of the residual in p, at a disturbed in-bore state (the disturbance of 0.2 mm
// puts the bands with 0.1–0.2 mm clearance into contact) with the pressure rising.
TEST_P(FiredParameterDerivative, MatchesCentralDifferenceOfResidual) {
  const FiredKey fk = GetParam();
  const std::string key = fk.key;
  const std::string text = std::string(fk.round) == "rifled" ? CoarseRifled() : CoarseApfsds();
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, fk.round, SolverNames(), {key}, 0.0);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  // Before the pressure peaks (0.9 and 1.5 ms): the shot-start pressure acts only until then.
  const double t = 0.5e-3;
  const double p = NumberAtKey(text, fk.round, key), h = 1e-4 * p;
  ResidualDifference d;
  ASSERT_NO_FATAL_FAILURE(CompareWithResidualDifference(*sens, text, key, p, h, t, y, yp, d));
  const double scale = d.scale, worst = d.worst, size = d.size;
  ASSERT_GT(scale, 0.0) << key << " does not enter the residual at the disturbed state";
  // As for the rod's keys above: rounding of both quotients only (the residual is affine in
  // the key, so the central difference has no truncation error); a wrong derivative is off
  // by O(scale).
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * size * (1.0 / h + 4.0 / p);
  EXPECT_LT(worst, 1e-9 * scale + rounding) << key;
  EXPECT_LT(rounding, 1e-3 * scale) << key << ": the check would be too weak";
}

INSTANTIATE_TEST_SUITE_P(
    BandPressureInterfaceKeys, FiredParameterDerivative,
    ::testing::Values(FiredKey{"rifled", "band.driving.stiffness"}, FiredKey{"rifled", "band.driving.damping"},
                      FiredKey{"rifled", "band.driving.friction"}, FiredKey{"rifled", "band.bourrelet.friction"},
                      FiredKey{"rifled", "band.driving.tilt_stiffness"}, FiredKey{"rifled", "band.bourrelet.stiffness"},
                      FiredKey{"rifled", "pressure.peak"}, FiredKey{"rifled", "pressure.shot_start"},
                      FiredKey{"apfsds", "band.driving.seat_force"},
                      FiredKey{"apfsds", "interface[0].radial_stiffness"},
                      FiredKey{"apfsds", "interface[0].axial_stiffness"},
                      FiredKey{"apfsds", "interface[0].torsional_stiffness"},
                      FiredKey{"apfsds", "interface[0].damping_time"}, FiredKey{"apfsds", "pressure.peak"}),
    [](const ::testing::TestParamInfo<FiredKey>& param_info) {
      std::string name = std::string(param_info.param.round) + "_" + param_info.param.key;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(SensitivityResidual, StatePartMatchesDirectionalDifference) {
  const std::string text = CoarseWhirl({{"part.rod.damping.stiffness_proportional", "1e-5"}});
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, "whirl", SolverNames(), {"part.rod.material.E"}, 0.0,
                                        JacobianActionMethod::kJacobian);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const size_t n = y.size();
  std::vector<double> s(n), sp(n), exact(n), rp(n), rm(n), yh(n), yph(n);
  for (size_t j = 0; j < n; ++j) {
    s[j] = 1e-3 * std::sin(1.7 * static_cast<double>(j) + 0.2);
    sp[j] = 1e-1 * std::cos(2.3 * static_cast<double>(j));
  }
  ASSERT_EQ(sens->JacobianAction(0.3, y, yp, s, sp, exact), EvalStatus::kOk);
  const double h = 1e-5;  // relative to s: the state moves by ≤ 1e-8 m, well inside the quadratic range
  for (const double sign : {1.0, -1.0}) {
    for (size_t j = 0; j < n; ++j) {
      yh[j] = y[j] + sign * h * s[j];
      yph[j] = yp[j] + sign * h * sp[j];
    }
    ASSERT_EQ(base.Residual(0.3, yh, yph, sign > 0 ? rp : rm), EvalStatus::kOk);
  }
  double scale = 0.0, worst = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const double fd = (rp[j] - rm[j]) / (2.0 * h);
    scale = std::max(scale, std::abs(fd));
    worst = std::max(worst, std::abs(exact[j] - fd));
  }
  // Central difference: truncation O(h²) and rounding |F| eps / h; 1e-6 of the scale, as the
  // model's own Jacobian checks (tests/models/shot_model_test.cpp) allow.
  EXPECT_LT(worst, 1e-6 * scale);
}

// The default state part, a directional difference of the residual along (s, s') (2 or 1
// residuals a parameter instead of a Jacobian), against the exact product with the model's
// AD Jacobian (itself checked against differences above and in shot_model_test), on the rod
// and on both fired rounds in bore (bands in contact, pressure, interface, rifling).
class DirectionalJacobianAction : public ::testing::TestWithParam<const char*> {};

TEST_P(DirectionalJacobianAction, MatchesTheExactJacobianProduct) {
  const std::string which = GetParam();
  const std::string text = which == "whirl"    ? CoarseWhirl({{"part.rod.damping.stiffness_proportional", "1e-5"}})
                           : which == "rifled" ? CoarseRifled()
                                               : CoarseApfsds();
  const std::string key = which == "whirl"    ? "part.rod.material.E"
                          : which == "rifled" ? "part.projectile.material.E"
                                              : "part.penetrator.material.E";
  const double t = which == "whirl" ? 0.3 : 1.0e-3;
  const ShotModel base = ModelOf(text);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const size_t n = y.size();
  // A direction like a sensitivity: components of the size of 1e-3 of each kind's disturbance.
  std::vector<double> s(n), sp(n), exact(n), approx(n);
  for (size_t j = 0; j < n; ++j) {
    s[j] = 1e-7 * std::sin(1.7 * static_cast<double>(j) + 0.2);
    sp[j] = 1e-4 * std::cos(2.3 * static_cast<double>(j));
  }
  const auto jacobian = MakeCaseSensitivity(base, text, which, SolverNames(), {key}, 0.0, JacobianActionMethod::kJacobian);
  ASSERT_EQ(jacobian->JacobianAction(t, y, yp, s, sp, exact), EvalStatus::kOk);
  double scale = 0.0;
  for (const double v : exact) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 0.0);
  struct Method {
    JacobianActionMethod method;
    double tolerance;
  };
  // Central: truncation O(1e-12) and rounding O(eps / 1e-6 = 2e-10) relative, allowed 1e-6 of
  // the scale as the model's Jacobian checks are. Forward: truncation O(1.5e-8 × the
  // residual's curvature) and rounding O(eps / 1.5e-8 = 1.5e-8), allowed 1e-4 of the scale.
  for (const Method m : {Method{JacobianActionMethod::kCentralDifference, 1e-6},
                         Method{JacobianActionMethod::kForwardDifference, 1e-4}}) {
    const auto sens = MakeCaseSensitivity(base, text, which, SolverNames(), {key}, 0.0, m.method);
    ASSERT_EQ(sens->JacobianAction(t, y, yp, s, sp, approx), EvalStatus::kOk);
    double worst = 0.0;
    for (size_t j = 0; j < n; ++j) worst = std::max(worst, std::abs(approx[j] - exact[j]));
    EXPECT_LT(worst, m.tolerance * scale) << which << " " << JacobianActionMethodName(m.method);
    EXPECT_EQ(sens->JacobianEvaluations(), 0) << "a difference method evaluated the Jacobian";
  }
}

INSTANTIATE_TEST_SUITE_P(Models, DirectionalJacobianAction, ::testing::Values("whirl", "rifled", "apfsds"));

TEST(SensitivityParameters, KeysTheResidualIsNotAffineInAreRefusedByName) {
  const std::string text = CoarseWhirl();
  const ShotModel base = ModelOf(text);
  // A bow is exact (bow_tangent.h) except where something else follows the bowed
  // reference geometry nonlinearly: here a penalty pin's default stiffness, 1e4 · 12EI/l³ of
  // the bowed element.
  const std::string penalty = CoarseWhirl({{"pin[0].method", "\"penalty\""}});
  for (const char* key : {"part.rod.bow.amplitude_y"}) {
    try {
      (void)MakeCaseSensitivity(ModelOf(penalty), penalty, "whirl", SolverNames(), {key}, 0.0);
      ADD_FAILURE() << key << " was accepted";
    } catch (const NotAffineError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("penalty stiffness"), std::string::npos) << e.what();
    }
  }
  // A bow of a rigid shot (its CG and inertias move with the bow nonlinearly) and with a
  // [barrel] (the tank gun, coarse): refused, the reason named.
  struct Refused {
    std::string text, key, reason;
  };
  const std::vector<CaseOverride> rifled_bow = {{"part.projectile.elements", "6"}, {"run.shot_model", "\"rigid\""},
                                                {"part.projectile.bow.shape", "\"half-sine\""},
                                                {"part.projectile.bow.amplitude_y", "1e-4"}};
  for (const Refused& r :
       {Refused{CaseText("rifled_30mm.toml", rifled_bow), "part.projectile.bow.amplitude_y", "rigid"},
        Refused{CaseText("tank_gun_120mm.toml",
                         {{"part.penetrator.elements", "8"},
                          {"part.sabot.elements", "4"},
                          {"barrel.sections", "\"" + std::string(SHOTDYN_SOURCE_DIR) + "/cases/tank_gun_120mm_barrel.csv\""}}),
                "part.penetrator.bow.amplitude_y", "[barrel]"}}) {
    try {
      (void)MakeCaseSensitivity(ModelOf(r.text), r.text, "case", SolverNames(), {r.key}, 0.0);
      ADD_FAILURE() << r.key << " was accepted (" << r.reason << ")";
    } catch (const NotAffineError& e) {
      EXPECT_EQ(e.key(), r.key);
      EXPECT_NE(std::string(e.what()).find(r.reason), std::string::npos) << e.what();
    }
  }
  // The fired rounds' keys that enter nonlinearly and have no exact derivative here: the
  // pressure's time to peak (in the curve's shape), the rifling's twist (k = 2π/(twist ·
  // calibre) in the coupling).
  const std::string rifled = CoarseRifled();
  const ShotModel rifled_model = ModelOf(rifled);
  for (const char* key : {"pressure.time_to_peak", "bore.rifling.twist"}) {
    try {
      (void)MakeCaseSensitivity(rifled_model, rifled, "rifled", SolverNames(), {key}, 0.0);
      ADD_FAILURE() << key << " was accepted";
    } catch (const NotAffineError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_NE(std::string(e.what()).find("not affine"), std::string::npos) << e.what();
    }
  }
  // A Poisson ratio of a rigid part does not enter the model: refused by name.
  const std::string rigid = CaseText("rifled_30mm.toml", {{"part.projectile.elements", "6"}, {"run.shot_model", "rigid"}});
  try {
    (void)MakeCaseSensitivity(ModelOf(rigid), rigid, "rigid", SolverNames(), {"part.projectile.material.nu"}, 0.0);
    ADD_FAILURE() << "the rigid part's nu was accepted";
  } catch (const NotAffineError& e) {
    EXPECT_EQ(e.key(), "part.projectile.material.nu");
  }
  EXPECT_THROW((void)MakeCaseSensitivity(base, text, "whirl", SolverNames(), {"part.rod.material.Q"}, 0.0),
               InputError);
  EXPECT_THROW((void)MakeCaseSensitivity(base, text, "whirl", SolverNames(), {"part.rod.elements"}, 0.0),
               InputError);  // an integer count
}

// Keys with an exact tangent or AD derivative (models/sensitivity/tangent_models.h): a
// Poisson ratio, a band's tilt angles, a band's clearance. The residual is not affine in them, so the central difference of the
// residual in p that checks ∂F/∂p has a truncation error: (h/p_s)² relative, p_s the scale
// on which F bends (ν: the distance to the Möbius pole of Φ(ν)'s entries, ≥ 1; tilt: 1 rad;
// clearance: the contact smoothing ε = 1 µm),
// ≤ 1e-8 at the steps below; it is allowed 1e-6 of the scale, a wrong derivative (a missing
// torsion or bending term, a wrong sign) is off by O(10 %) of it or more.
struct TangentKey {
  const char* round;  // "whirl", "rifled" or "apfsds"
  const char* key;
  double h;           // the difference step
};

class SensitivityTangentParameterDerivative : public ::testing::TestWithParam<TangentKey> {};

TEST_P(SensitivityTangentParameterDerivative, MatchesCentralDifferenceOfResidual) {
  const TangentKey tk = GetParam();
  const std::string key = tk.key, which = tk.round;
  const std::string text = which == "whirl"    ? CoarseWhirl({{"part.rod.damping.stiffness_proportional", "1e-5"}})
                           : which == "rifled" ? CoarseRifled()
                                               : CoarseApfsds();
  const double t = which == "whirl" ? 0.3 : 0.5e-3;
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, which, SolverNames(), {key}, 0.0);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const double p = NumberAtKey(text, which, key), h = tk.h;
  ResidualDifference d;
  ASSERT_NO_FATAL_FAILURE(CompareWithResidualDifference(*sens, text, key, p, h, t, y, yp, d));
  const double scale = d.scale, worst = d.worst, size = d.size;
  ASSERT_GT(scale, 0.0) << key << " does not enter the residual at the disturbed state";
  const double step = sens->Parameter(0).step;
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * size * (1.0 / h + 1.0 / std::abs(step));
  EXPECT_LT(worst, 1e-6 * scale + rounding) << key << ": worst " << worst << " of " << scale;
  EXPECT_LT(rounding, 1e-3 * scale) << key << ": the check would be too weak";
  std::printf("%-32s |dF/dp| %.4e, worst difference %.3e (%.2e of it)\n", key.c_str(), scale, worst, worst / scale);
}

INSTANTIATE_TEST_SUITE_P(
    NuTiltClearance, SensitivityTangentParameterDerivative,
    ::testing::Values(TangentKey{"whirl", "part.rod.material.nu", 3e-5}, TangentKey{"rifled", "part.projectile.material.nu", 3e-5},
                      TangentKey{"apfsds", "part.penetrator.material.nu", 3e-5},
                      TangentKey{"apfsds", "part.sabot.material.nu", 3e-5},
                      TangentKey{"rifled", "band.driving.tilt[1]", 1e-7},   // tilt 1 mrad
                      TangentKey{"rifled", "band.driving.tilt[0]", 1e-7},   // tilt 0: the zero-value step
                      TangentKey{"apfsds", "band.driving.tilt[0]", 5e-8},   // 0.5 mrad
                      // Clearances: the law bends on the smoothing ε = 1 µm, so h ≪ ε
                      // ((h/ε)² ≤ 1e-8) and the rounding term stays below 1e-6 of the scale.
                      TangentKey{"rifled", "band.bourrelet.clearance", 1e-10},   // 0.1 mm
                      TangentKey{"rifled", "band.driving.clearance", 1e-10},     // −0.1 mm, engraved
                      TangentKey{"apfsds", "band.front.clearance", 1e-10},       // 0.2 mm
                      TangentKey{"apfsds", "band.driving.clearance", 1e-10},     // interference
                      // Offsets: the band centre moves with them, so the law bends on the
                      // same ε = 1 µm as for a clearance, and on the rifling's and the
                      // lever's scales (≥ the calibre); h as for the clearances. The driving
                      // bands are seated (the initial state moves too, checked below), the
                      // rifled round's is the engraved rifling's band (its coupling moves).
                      TangentKey{"rifled", "band.driving.offset[0]", 1e-10},     // 20 µm
                      TangentKey{"rifled", "band.bourrelet.offset[1]", 1e-10},   // 0: the zero-value step
                      TangentKey{"apfsds", "band.driving.offset[1]", 1e-10},     // 30 µm
                      TangentKey{"apfsds", "band.front.offset[0]", 1e-10},       // 50 µm
                      // The bow (1 mm): F bends on the scale of the elements' length (0.1 m)
                      // and of the chord angles' π d0/L, so (h/p_s)² ≤ 1e-10 at h = 0.1 µm.
                      TangentKey{"whirl", "part.rod.bow.amplitude_y", 1e-7}),
    [](const ::testing::TestParamInfo<TangentKey>& param_info) {
      std::string name = std::string(param_info.param.round) + "_" + param_info.param.key;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// dk_local/dν of tangent_models.cpp against a central difference of the element built at
// ν ± h (MakeElementStiffness with G = E/(2(1+ν)), MakeBeamElement), for a tube and a solid
// section, short (shear-flexible, Φ ≈ 1) and long: truncation (h/(1+ν))² ≈ 1e-10 relative,
// rounding eps |k| / h ≈ 1e-11 relative; allowed 1e-7 of the largest entry.
TEST(SensitivityTangentModels, PoissonDerivativeOfLocalStiffnessMatchesDifferences) {
  const double e = 205e9, nu = 0.29, h = 1e-5;
  for (const TubeSection section : {TubeSection{0.030, 0.016}, TubeSection{0.020, 0.0}}) {
    for (const double l : {0.004, 0.05}) {
      auto k_at = [&](double v) {
        const ElementStiffness s = MakeElementStiffness(section, e, e / (2.0 * (1.0 + v)), l);
        return MakeBeamElement(s, 0.0, Vec3<double>(0, 0, 0), Vec3<double>(l, 0, 0), Quat<double>(1, 0, 0, 0),
                               Quat<double>(1, 0, 0, 0))
            .k_local;
      };
      const ElementStiffness s0 = MakeElementStiffness(section, e, e / (2.0 * (1.0 + nu)), l);
      const LocalStiffness exact = LocalStiffnessPoissonDerivative(s0, section, nu);
      const LocalStiffness fd = (k_at(nu + h) - k_at(nu - h)) / (2.0 * h);
      EXPECT_GT(s0.phi, 0.0);
      EXPECT_LT((exact - fd).cwiseAbs().maxCoeff(), 1e-7 * fd.cwiseAbs().maxCoeff())
          << "d_o " << section.outer_diameter_m << " l " << l << " phi " << s0.phi << "\nexact\n" << exact << "\nfd\n" << fd;
    }
  }
}

// The band axis and its tilt derivatives against the quaternion composition R_z(θ_z) R_y(θ_y)
// the case's tilt is built with (models/loads/build_loads.cpp) and its central differences:
// truncation h²/6 ≈ 2e-13, rounding eps / h ≈ 2e-10; allowed 1e-8.
TEST(SensitivityTangentModels, BandAxisDerivativeMatchesDifferencesOfTheRotation) {
  auto axis = [](double ty, double tz) {
    const Quat<double> q = QuatMultiply<double>(QuatFromRotationVector(Vec3<double>(0, 0, tz)),
                                                QuatFromRotationVector(Vec3<double>(0, ty, 0)));
    return Vec3<double>(QuatToMatrix<double>(q).col(0));
  };
  const double h = 1e-6;
  for (const auto& [ty, tz] : {std::pair{0.0, 0.0}, std::pair{0.5e-3, 1e-3}, std::pair{0.3, -0.7}}) {
    EXPECT_LT((BandAxis(ty, tz) - axis(ty, tz)).norm(), 1e-15);
    const Vec3<double> fy = (axis(ty + h, tz) - axis(ty - h, tz)) / (2.0 * h);
    const Vec3<double> fz = (axis(ty, tz + h) - axis(ty, tz - h)) / (2.0 * h);
    EXPECT_LT((BandAxisDerivative(ty, tz, 0) - fy).norm(), 1e-8) << ty << " " << tz;
    EXPECT_LT((BandAxisDerivative(ty, tz, 1) - fz).norm(), 1e-8) << ty << " " << tz;
  }
}

// The bowed pinned–pinned rod driven at Ω below its first bending frequency ω₁, with
// mass-proportional (external) damping c, settles into synchronous whirl; for the first
// mode q'' + c q' + ω₁² (q − d₀ e^{iΩt}) = 0 (complex transverse displacement at mid-span)
// the steady radius is
//   a = d₀ W / √D,  W = ω₁²,  D = (W − Ω²)² + c² Ω²   (→ d₀ / (1 − Ω²/ω₁²) as c → 0),
// and with W ∝ E:  E ∂a/∂E = W ∂a/∂W = a (1 − W (W − Ω²) / D);  ∂a/∂d₀ = W / √D (= a/d₀).
struct DrivenWhirl {
  double spin = 0.0, c = 0.0, d0 = 0.0, e = 0.0;
  double radius = 0.0, d_radius = 0.0;  // a at t_end and ∂a/∂p from the IDAS sensitivity
  long steps = 0;
  /// ω₁² of the discretised rod from its own steady radius (inverting a(W) above), so the
  /// checks are on the derivatives, not on the 10-element frequency.
  [[nodiscard]] double W() const {
    const double o2 = spin * spin;
    // a² D = d0² W²  ⇔  (a² − d0²) W² − 2 a² Ω² W + a² (Ω⁴ + c² Ω²) = 0, larger root (W > Ω²).
    const double qa = radius * radius - d0 * d0, qb = -2.0 * radius * radius * o2,
                 qc = radius * radius * (o2 * o2 + c * c * o2);
    return (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  }
  [[nodiscard]] double D() const {
    const double o2 = spin * spin, w = W();
    return (w - o2) * (w - o2) + c * c * o2;
  }
};

DrivenWhirl SolveDrivenWhirl(const std::string& key) {
  const double omega1_ref = 127.549;  // rad/s, the case's analytic π²/L² √(EI/ρA)
  DrivenWhirl out;
  out.spin = 0.6 * omega1_ref;
  out.c = 20.0;
  out.d0 = 1e-3;
  const double t_end = 1.0;
  const std::string text = CoarseWhirl({{"spin_drive[0].spin_rate", Full(out.spin)},
                                        {"initial.spin_rate", Full(out.spin)},
                                        {"part.rod.damping.nodal_linear", Full(out.c)},
                                        {"run.t_end", Full(t_end)}});
  const CaseInput input = ReadCaseInputString(text, "whirl", SolverNames());
  const ShotModel model(input.spec);
  out.e = NumberAtKey(text, "whirl", "part.rod.material.E");
  EXPECT_EQ(NumberAtKey(text, "whirl", "part.rod.bow.amplitude_y"), out.d0);
  const auto sens = MakeCaseSensitivity(model, text, "whirl", SolverNames(), {key}, 0.0);
  const int mid = model.GlobalNode(0, 5);
  const size_t iy = static_cast<size_t>(kNodeStateSize * mid + node_offset::kPosition + 1);

  std::vector<double> y0(static_cast<size_t>(model.Size())), yp0(y0.size());
  model.InitialState(0.0, y0, yp0);
  std::vector<double> times;
  for (int k = 1; k <= 100; ++k) times.push_back(t_end * k / 100.0);
  std::vector<double> s_last;
  IdaSolver solver(IdaLinearSolverKind::kKlu, input.spec.solver);
  solver.RequestSensitivities({sens.get(), [&](double, std::span<const std::span<const double>> s,
                                   std::span<const std::span<const double>>) {
                                 s_last.assign(s[0].begin(), s[0].end());
                               }});
  const SolverSummary summary = solver.Solve(model, 0.0, y0, yp0, times, [&](double, std::span<const double> y,
                                                                            std::span<const double>) {
    const double yy = y[iy], zz = y[iy + 1];
    out.radius = std::hypot(yy, zz);
    out.d_radius = (yy * s_last[iy] + zz * s_last[iy + 1]) / out.radius;
    return true;
  });
  EXPECT_TRUE(summary.Succeeded()) << summary.message;
  out.steps = summary.steps;
  // That frequency must still be the analytic one within 2 % (lumped-mass 10-element rod).
  EXPECT_NEAR(std::sqrt(out.W()), omega1_ref, 0.02 * omega1_ref);
  return out;
}

TEST(WhirlSensitivity, SteadyRadiusSensitivityToEMatchesAnalytic) {
  const DrivenWhirl run = SolveDrivenWhirl("part.rod.material.E");
  const double w = run.W(), o2 = run.spin * run.spin;
  const double analytic = run.radius * (1.0 - w * (w - o2) / run.D()) / run.e;
  RecordProperty("radius_m", std::to_string(run.radius));
  RecordProperty("da_dE_ids", std::to_string(run.d_radius));
  RecordProperty("da_dE_analytic", std::to_string(analytic));
  std::printf("whirl: a = %.6e m, omega1 = %.4f rad/s, da/dE IDAS %.6e, analytic %.6e (ratio %.5f), %ld steps\n",
              run.radius, std::sqrt(w), run.d_radius, analytic, run.d_radius / analytic, run.steps);
  // The 1 %: the transient has decayed as e^{−c t/2} = e^{−10} by t_end and IDAS
  // holds the sensitivities to the state's tolerances (rtol 1e-6).
  EXPECT_NEAR(run.d_radius, analytic, 0.01 * std::abs(analytic));
}

// The same steady whirl differentiated by the bow amplitude d₀ (bow_tangent.h: the stress-free
// geometry, the elements' reference data and the initial state, s(0) ≠ 0).
TEST(WhirlSensitivity, SteadyRadiusSensitivityToBowMatchesAnalytic) {
  const DrivenWhirl run = SolveDrivenWhirl("part.rod.bow.amplitude_y");
  const double analytic = run.W() / std::sqrt(run.D());  // ∂a/∂d₀ = W/√D, = a/d₀ with W from a
  RecordProperty("da_dd0_ids", std::to_string(run.d_radius));
  RecordProperty("da_dd0_analytic", std::to_string(analytic));
  std::printf("whirl: a = %.6e m, da/dd0 IDAS %.6e, analytic %.6e (ratio %.5f), %ld steps\n", run.radius,
              run.d_radius, analytic, run.d_radius / analytic, run.steps);
  // The 1 %: as for E, the transient has decayed by e^{−10} at t_end, and the model is
  // linear in d₀ up to its geometric nonlinearity, O((π d₀/L)²) ≈ 1e-5 relative.
  EXPECT_NEAR(run.d_radius, analytic, 0.01 * std::abs(analytic));
}

// ∂K_l/∂l0 of bow_tangent.cpp against a central difference of the element built at l ± h
// (MakeElementStiffness, whose Φ ∝ 1/l², then MakeBeamElement) for a tube and a solid
// section, short (shear-flexible, Φ ≈ 1) and long: truncation (h/l)² = 1e-12 relative,
// rounding eps / 1e-6 ≈ 2e-10 relative; allowed 1e-7 of the largest entry.
TEST(SensitivityBowTangent, LengthDerivativeOfLocalStiffnessMatchesDifferences) {
  const double e = 205e9, g = e / (2.0 * 1.29);
  for (const TubeSection section : {TubeSection{0.030, 0.016}, TubeSection{0.020, 0.0}}) {
    for (const double l : {0.004, 0.05}) {
      auto k_at = [&](double length) {
        return MakeBeamElement(MakeElementStiffness(section, e, g, length), 0.0, Vec3<double>(0, 0, 0),
                               Vec3<double>(length, 0, 0), Quat<double>(1, 0, 0, 0), Quat<double>(1, 0, 0, 0))
            .k_local;
      };
      const double h = 1e-6 * l;
      const ElementStiffness s0 = MakeElementStiffness(section, e, g, l);
      const LocalStiffness exact = LocalStiffnessLengthDerivative(s0);
      const LocalStiffness fd = (k_at(l + h) - k_at(l - h)) / (2.0 * h);
      EXPECT_GT(s0.phi, 0.0);
      EXPECT_LT((exact - fd).cwiseAbs().maxCoeff(), 1e-7 * fd.cwiseAbs().maxCoeff())
          << "d_o " << section.outer_diameter_m << " l " << l << " phi " << s0.phi << "\nexact\n" << exact << "\nfd\n" << fd;
    }
  }
}

/// The bow's s(0), s'(0) (parameter 0 of `sens`, `key` at p) against the central
/// differences of InitialState of the models built at p ± h: largest |difference| and
/// largest |exact − difference| for s and s'.
struct InitialDifference {
  double scale_s = 0.0, worst_s = 0.0, scale_sp = 0.0, worst_sp = 0.0;
};

InitialDifference CompareWithInitialStateDifference(const AffineSensitivity& sens, const ShotModel& base,
                                                    const std::string& text, const std::string& key, double p,
                                                    double h) {
  const size_t n = static_cast<size_t>(base.Size());
  std::vector<double> s0(n), sp0(n), yp(n), ypp(n), ym(n), ypm(n);
  sens.InitialSensitivity(0, 0.0, s0, sp0);
  ModelOf(text, {{key, Full(p + h)}}).InitialState(0.0, yp, ypp);
  ModelOf(text, {{key, Full(p - h)}}).InitialState(0.0, ym, ypm);
  InitialDifference d;
  for (size_t j = 0; j < n; ++j) {
    const double fd = (yp[j] - ym[j]) / (2.0 * h), fdp = (ypp[j] - ypm[j]) / (2.0 * h);
    d.scale_s = std::max(d.scale_s, std::abs(fd));
    d.scale_sp = std::max(d.scale_sp, std::abs(fdp));
    d.worst_s = std::max(d.worst_s, std::abs(s0[j] - fd));
    d.worst_sp = std::max(d.worst_sp, std::abs(sp0[j] - fdp));
  }
  std::printf("%s s(0): |s| %.4e worst %.3e (%.2e), |s'| %.4e worst %.3e (%.2e)\n", key.c_str(), d.scale_s, d.worst_s,
              d.worst_s / d.scale_s, d.scale_sp, d.worst_sp, d.worst_sp / d.scale_sp);
  return d;
}

// The bow's initial sensitivity s(0) = ∂y0/∂p, s'(0) = ∂y'0/∂p against central differences
// of InitialState of the models built at d₀ ± h (an initial angular velocity besides the spin,
// so the ω0 × (p − cg) velocities and the body rates of the tilted node axes all move). y0 is
// not affine in d₀ (the axes q0 follow the bowed tangent), so the difference has a truncation
// error ≈ (π h/L)² ≈ 1e-9 relative at h = 10 µm; rounding: eps |y0| / h ≈ 2e-11 for s, and for
// s' the stress-free elastic forces' rounding over the nodes' small rotary inertia, eps EI/l /
// (ρ I l) / h ≈ 1e-6 of the largest s'. Allowed 1e-7 (s) and 1e-5 (s') of the largest entry;
// a missing term (the spin × δp velocities, the δR body rates) is off by O(1) of it.
TEST(SensitivityBowTangent, InitialSensitivityMatchesDifferencesOfTheInitialState) {
  const std::string key = "part.rod.bow.amplitude_y";
  const std::string text = CoarseWhirl({{"part.rod.damping.stiffness_proportional", "1e-5"},
                                        {"initial.angular_velocity", "[0.0, 3.0, -2.0]"}});
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, "whirl", SolverNames(), {key}, 0.0);
  const double p = NumberAtKey(text, "whirl", key), h = 1e-5 * 1.0;
  const InitialDifference d = CompareWithInitialStateDifference(*sens, base, text, key, p, h);
  ASSERT_GT(d.scale_s, 0.0);
  ASSERT_GT(d.scale_sp, 0.0);
  EXPECT_LT(d.worst_s, 1e-7 * d.scale_s);
  EXPECT_LT(d.worst_sp, 1e-5 * d.scale_sp);
}

// The bow of a fired round at a seated start (initial.seated, the default), where the
// seating shift (ShotModel::SeatingShift: the mean offset of the seated bands' reference
// centres from the bore axis, taken off every node) follows the bowed reference, and on the
// default round, where the bowed penetrator's interface links to the sabot have reference
// offsets d0_L and frames c_i that follow it: s(0), s'(0) against central differences of the
// initial state, with an initial angular velocity (the ω0 × shift velocities; s' from the
// gyroscopic moments of the tilted axes).
//   rifled (6 elements, 0.1 mm half-sine bow of the 0.12 m projectile, its engraved band
//     seated): δshift_y = −δc_y of the band at 0.015 m, ≈ −0.38, every node's s moves by it.
//   apfsds (8 + 4 elements, the default 0.1 mm bow of the 0.7 m rod; its seated band is on
//     the sabot, so no shift): s'(0) = −(∂F/∂y s0 + ∂F/∂p)/D, where the interface's ∂F/∂p
//     (k_a l ≈ 4e9 N/m times δd0) must cancel its ∂F/∂y s0 to leave the gyroscopic s'.
//   apfsds_sabot (the same with a 0.1 mm half-sine bow of the 0.33 m sabot instead): the
//     outer part of the links bowed, and its seated driving band at 0.03 m shifts every node.
// Truncation: y0 bends in d₀ on the scale of the chord angles, (π h/L)² ≤ 1e-8 (rifled, L =
// 0.12 m, h = 5 µm), ≤ 2e-10 (apfsds, L = 0.7 m, h = 10 µm); rounding of s: eps |y0| / h ≤
// 1e-10; s allowed 1e-7. s' carries the rounding of the stress-free forces over the masses,
// divided by h: for the apfsds' links eps · k_a l · |y0| / (m h) ≈ 2.2e-16 · 4e9 · 0.5 /
// (0.6 · 1e-5) ≈ 0.07, 4e-7 of its largest s' (1.7e5) at worst; allowed 1e-5 (measured
// 7e-9 and 2e-9, see the printout). Without the shift's term the rifled s is off by 1e-2 of
// its scale (the shift's 0.77 on every node's position) and s' by 0.5; without the links'
// term the apfsds s' is off by 8e5 of it (tried by hand).
struct SeatedBow {
  const char* round;
  double h;
};

class SeatedOrInterfaceBow : public ::testing::TestWithParam<SeatedBow> {};

TEST_P(SeatedOrInterfaceBow, InitialSensitivityMatchesDifferencesOfTheInitialState) {
  const SeatedBow sb = GetParam();
  const std::string which = sb.round;
  const std::vector<CaseOverride> spin = {{"initial.angular_velocity", "[0.0, 3.0, -2.0]"}};
  std::string text, key;
  if (which == "rifled") {
    key = "part.projectile.bow.amplitude_y";
    text = CaseText("rifled_30mm.toml", {{"part.projectile.elements", "6"},
                                         {"part.projectile.bow.shape", "\"half-sine\""},
                                         {key, "1e-4"}, spin[0]});
  } else if (which == "apfsds") {
    key = "part.penetrator.bow.amplitude_y";
    text = CaseText("apfsds_120mm.toml", {{"part.penetrator.elements", "8"}, {"part.sabot.elements", "4"}, spin[0]});
  } else {
    key = "part.sabot.bow.amplitude_y";
    text = CaseText("apfsds_120mm.toml", {{"part.penetrator.elements", "8"}, {"part.sabot.elements", "4"},
                                          {"part.penetrator.bow.amplitude_y", "0.0"},
                                          {"part.sabot.bow.shape", "\"half-sine\""}, {key, "1e-4"}, spin[0]});
  }
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, which, SolverNames(), {key}, 0.0);
  const double p = NumberAtKey(text, "case", key);
  const InitialDifference d = CompareWithInitialStateDifference(*sens, base, text, key, p, sb.h);
  ASSERT_GT(d.scale_s, 0.0);
  ASSERT_GT(d.scale_sp, 0.0);
  EXPECT_LT(d.worst_s, 1e-7 * d.scale_s);
  EXPECT_LT(d.worst_sp, 1e-5 * d.scale_sp);
}

INSTANTIATE_TEST_SUITE_P(Rounds, SeatedOrInterfaceBow,
                         ::testing::Values(SeatedBow{"rifled", 5e-6}, SeatedBow{"apfsds", 1e-5},
                                           SeatedBow{"apfsds_sabot", 5e-6}),
                         [](const ::testing::TestParamInfo<SeatedBow>& param_info) { return std::string(param_info.param.round); });

// A seated band's offset moves the initial state: the seating shift centres the seated bands
// in the bore, so every node starts shifted by −(its share of) the band centre's move, with
// spin × shift and ω0 × shift velocities (an initial spin and angular velocity are set so
// both show). s(0) = ∂y0/∂p and s'(0) = ∂y'0/∂p against central differences of InitialState
// of the models built at o ± h. y0 is affine in o, so s(0) has only rounding, eps |y0| / h ≈
// 2e-16 · 1e3 m/s / 1e-9 ≈ 2e-4 absolute against |s| ≈ Ω ≈ 1e3 m/s per m (allowed 1e-6 of the
// largest entry). y'0 = −F(y0, 0) / D is not affine: the contact law bends on ε = 1 µm,
// truncation (h/ε)² = 1e-6 relative at h = 1 nm; its rounding is eps |y'0| / h. Allowed 1e-4
// of the largest s'; a missing term (the seating's s0 in D s'0 = −(∂F/∂y s0 + ∂F/∂p), the
// rifling's share of ∂F/∂p) is off by O(1) of it. Both a seated band (driving, engraved)
// and an unseated one (its s(0) is 0) are checked.
TEST(SensitivityBandOffset, InitialSensitivityMatchesDifferencesOfTheInitialState) {
  for (const char* key : {"band.driving.offset[0]", "band.driving.offset[1]", "band.bourrelet.offset[0]"}) {
    const std::string text = CaseText("rifled_30mm.toml", {{"part.projectile.elements", "6"},
                                                            {"initial.spin_rate", "1000.0"},
                                                            {"initial.angular_velocity", "[0.0, 3.0, -2.0]"}});
    const ShotModel base = ModelOf(text);
    const auto sens = MakeCaseSensitivity(base, text, "rifled", SolverNames(), {key}, 0.0);
    const InitialDifference d =
        CompareWithInitialStateDifference(*sens, base, text, key, NumberAtKey(text, "rifled", key), 1e-9);
    const double scale_s = d.scale_s, worst_s = d.worst_s, scale_sp = d.scale_sp, worst_sp = d.worst_sp;
    if (std::string(key).find("driving") != std::string::npos) {
      ASSERT_GT(scale_s, 0.0) << key << ": a seated band's offset does not move the initial state";
      ASSERT_GT(scale_sp, 0.0) << key;
      EXPECT_LT(worst_s, 1e-6 * scale_s) << key;
      EXPECT_LT(worst_sp, 1e-4 * scale_sp) << key;
    } else {
      // The bourrelet (0.1 mm clearance) neither seats nor touches at t0: both are 0, as
      // the differences are.
      EXPECT_EQ(scale_s + scale_sp, 0.0) << key << ": an unseated, untouching band's offset moved the start";
      EXPECT_EQ(worst_s + worst_sp, 0.0) << key;
    }
  }
}

/// ∂F/∂p of parameter 0 of `sens` at (t, y, y') and the central difference of the residuals of
/// `text` with `key` at p ± h.
void ParameterDerivativeAndDifference(const AffineSensitivity& sens, const std::string& text, const std::string& key,
                                      double p, double h, double t, const std::vector<double>& y,
                                      const std::vector<double>& yp, std::vector<double>& exact,
                                      std::vector<double>& fd, double& size) {
  std::vector<double> rp(y.size()), rm(y.size());
  exact.assign(y.size(), 0.0);
  fd.assign(y.size(), 0.0);
  ASSERT_EQ(sens.ParameterDerivative(0, t, y, yp, exact), EvalStatus::kOk);
  ASSERT_EQ(ModelOf(text, {{key, Full(p + h)}}).Residual(t, y, yp, rp), EvalStatus::kOk);
  ASSERT_EQ(ModelOf(text, {{key, Full(p - h)}}).Residual(t, y, yp, rm), EvalStatus::kOk);
  for (size_t j = 0; j < y.size(); ++j) {
    fd[j] = (rp[j] - rm[j]) / (2.0 * h);
    size = std::max(size, std::abs(rp[j]));
  }
}

// The bow of a fired round's projectile (0.1 mm, the rifled 30 mm round, its engraved band
// seated): the bands, the engraved rifling's coupling, the pressure are placed by station
// and local offset, so ∂F/∂p is the elements' and pins' alone (the seating moves y0, not F);
// checked, in bore with the bands in contact, against a central difference of the residual
// in the amplitude (truncation (h/p_s)², p_s ≥ the elements' length 18 mm, ≤ 1e-10 at h = 10
// nm; allowed 1e-6 of the scale plus the rounding of both quotients).
TEST(SensitivityBowTangent, FiredRoundParameterDerivativeMatchesCentralDifferenceOfResidual) {
  const std::string key = "part.projectile.bow.amplitude_y";
  const std::string text = CaseText("rifled_30mm.toml", {{"part.projectile.elements", "6"},
                                                         {"part.projectile.bow.shape", "\"half-sine\""},
                                                         {"part.projectile.bow.amplitude_y", "1e-4"}});
  const ShotModel base = ModelOf(text);
  const auto sens = MakeCaseSensitivity(base, text, "rifled", SolverNames(), {key}, 0.0);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const double t = 0.5e-3;
  const double p = NumberAtKey(text, "rifled", key), h = 1e-8;
  ResidualDifference d;
  ASSERT_NO_FATAL_FAILURE(CompareWithResidualDifference(*sens, text, key, p, h, t, y, yp, d));
  const double scale = d.scale, worst = d.worst, size = d.size;
  ASSERT_GT(scale, 0.0);
  const double step = sens->Parameter(0).step;
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * size * (1.0 / h + 1.0 / std::abs(step));
  std::printf("rifled bow |dF/dp| %.4e, worst difference %.3e (%.2e of it), rounding bound %.2e\n", scale, worst,
              worst / scale, rounding / scale);
  EXPECT_LT(worst, 1e-6 * scale + rounding);
  EXPECT_LT(rounding, 1e-3 * scale) << "the check would be too weak";
}

// The default round's bow (cases/apfsds_120mm.toml, coarse: 8 + 4 elements; the penetrator's
// 0.1 mm half-sine): besides the elements, the penetrator's interface links to the sabot,
// whose reference offsets d0_L and frames c_i follow the bowed reference (bow_tangent.h). ∂F/∂p
// in bore (t = 0.5 ms, the disturbed state) against a central difference of the residual in
// the amplitude, all of it and the interface's part alone: the interface's loads are linear
// in its stiffnesses (radial, axial, torsional; the dashpots are τ k), so the part is the
// difference between the case with them doubled and the case itself, exact and differenced
// alike. Truncation (h/p_s)², p_s ≥ the elements' length 83 mm and the chord angles' scale
// 1 rad, ≤ 2e-12 at h = 0.1 µm; allowed 1e-9 of each scale plus the rounding of both
// quotients (measured 3e-11 and 7e-13 of them). Without the links' term the difference is
// 1.00 of the interface part (the part is 2.2e9 of the whole 2.2e9); without the frames'
// δc_i alone, 3e-8 of it (the torsional links are soft; tried by hand; the link's own test,
// part_interface_test.cpp, checks δc_i at O(1)). Also with the sabot bowed instead (0.1 mm
// half-sine; elements 82 mm long): the links' outer part.
class DefaultRoundBow : public ::testing::TestWithParam<const char*> {};

TEST_P(DefaultRoundBow, ParameterDerivativeMatchesCentralDifferenceOfResidual) {
  const std::string part = GetParam();
  const std::string key = "part." + part + ".bow.amplitude_y";
  std::vector<CaseOverride> coarse = {{"part.penetrator.elements", "8"}, {"part.sabot.elements", "4"}};
  if (part == "sabot")
    coarse.insert(coarse.end(), {{"part.penetrator.bow.amplitude_y", "0.0"},
                                 {"part.sabot.bow.shape", "\"half-sine\""},
                                 {key, "1e-4"}});
  std::vector<CaseOverride> doubled = coarse;
  doubled.push_back({"interface[0].radial_stiffness", "4.0e10"});
  doubled.push_back({"interface[0].axial_stiffness", "1.0e11"});
  doubled.push_back({"interface[0].torsional_stiffness", "2.0e6"});
  const std::string text = CaseText("apfsds_120mm.toml", coarse), stiff = CaseText("apfsds_120mm.toml", doubled);
  const ShotModel base = ModelOf(text), base_stiff = ModelOf(stiff);
  const auto sens = MakeCaseSensitivity(base, text, "apfsds", SolverNames(), {key}, 0.0);
  const auto sens_stiff = MakeCaseSensitivity(base_stiff, stiff, "apfsds", SolverNames(), {key}, 0.0);
  std::vector<double> y, yp;
  DisturbedState(base, y, yp);
  const double t = 0.5e-3;
  const double p = NumberAtKey(text, "apfsds", key), h = 1e-7;
  std::vector<double> exact, fd, exact2, fd2;
  double size = 0.0;
  ASSERT_NO_FATAL_FAILURE(ParameterDerivativeAndDifference(*sens, text, key, p, h, t, y, yp, exact, fd, size));
  ASSERT_NO_FATAL_FAILURE(ParameterDerivativeAndDifference(*sens_stiff, stiff, key, p, h, t, y, yp, exact2, fd2, size));
  double scale = 0.0, worst = 0.0, scale_i = 0.0, worst_i = 0.0;
  for (size_t j = 0; j < y.size(); ++j) {
    scale = std::max(scale, std::abs(fd[j]));
    worst = std::max(worst, std::abs(exact[j] - fd[j]));
    scale_i = std::max(scale_i, std::abs(fd2[j] - fd[j]));
    worst_i = std::max(worst_i, std::abs((exact2[j] - exact[j]) - (fd2[j] - fd[j])));
  }
  const double step = sens->Parameter(0).step;
  const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * size * (1.0 / h + 1.0 / std::abs(step));
  std::printf("apfsds %s bow |dF/dp| %.4e, worst difference %.3e (%.2e of it); interface part %.4e, worst %.3e (%.2e); "
              "rounding bound %.2e of the part\n",
              part.c_str(), scale, worst, worst / scale, scale_i, worst_i, worst_i / scale_i, rounding / scale_i);
  ASSERT_GT(scale_i, 0.0);
  EXPECT_LT(worst, 1e-9 * scale + rounding);
  EXPECT_LT(worst_i, 1e-9 * scale_i + 2.0 * rounding);
  EXPECT_LT(2.0 * rounding, 1e-3 * scale_i) << "the check would be too weak";
}

INSTANTIATE_TEST_SUITE_P(BowedPart, DefaultRoundBow, ::testing::Values("penetrator", "sabot"));

}  // namespace
}  // namespace shotdyn
