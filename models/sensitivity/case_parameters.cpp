#include "models/sensitivity/case_parameters.h"

#include <cstdio>
#include <filesystem>

#include "lib/io/case_input.h"
#include "lib/io/input_error.h"
#include "lib/io/number_text.h"
#include "models/sensitivity/bow_tangent.h"
#include "models/sensitivity/tangent_models.h"

namespace shotdyn {
namespace {

std::string FullPrecision(double v) { return FormatSignificant(v, 17); }

/// The folder relative CSV tables of the case resolve against: the case file's, when
/// `source_name` is its path (a name such as "<built-in default>" gives the current one).
std::string CaseDir(const std::string& source_name) {
  return std::filesystem::path(source_name).parent_path().string();
}

CaseSpec SpecAt(std::string_view case_text, const std::string& source_name, const std::vector<std::string>& solver_names,
                const std::string& key, double value) {
  return ReadCaseInputString(case_text, source_name, solver_names, {CaseOverride{key, FullPrecision(value)}},
                             CaseDir(source_name))
      .spec;
}

/// The step of a tangent key at a zero base value (the tilt of an untilted band): a typical
/// size of the key (1 mrad of tilt, 10 µm of clearance or offset, 0.1 of a Poisson ratio). The secant is exact whatever it is.
double ZeroValueStep(TangentTarget::Kind kind) {
  switch (kind) {
    case TangentTarget::Kind::kBandTilt: return 1e-3;       // rad
    case TangentTarget::Kind::kBandClearance: return 1e-5;  // m
    case TangentTarget::Kind::kBandOffset: return 1e-5;     // m
    default: return 0.1;                                    // a Poisson ratio
  }
}

/// The step of a bow key at a zero base value (an amplitude_z not set): 0.1 mm, a typical
/// bow. The secant of BowTangentSystem is exact whatever it is.
constexpr double kZeroBowStep_m = 1e-4;

}  // namespace

std::unique_ptr<AffineSensitivity> MakeCaseSensitivity(const ShotModel& base, std::string_view case_text,
                                                       const std::string& source_name,
                                                       const std::vector<std::string>& solver_names,
                                                       const std::vector<std::string>& keys, double t0,
                                                       JacobianActionMethod method) {
  std::vector<AffineParameter> parameters;
  const CaseSpec base_spec = ReadCaseInputString(case_text, source_name, solver_names, {}, CaseDir(source_name)).spec;
  for (const std::string& key : keys) {
    double value = 0.0;
    try {
      value = NumberAtKey(case_text, source_name, key);
    } catch (const InputError& e) {
      // NumberAtKey's expectation is about scaling a value (sweeps); say what is wanted here.
      throw InputError(source_name, key, 0,
                       "expected a numeric case key to differentiate (" + e.key() + ": " + e.expectation() + ")");
    }
    // A tangent key (tangent_models.h: a Poisson ratio, a band tilt) is recognised from the
    // case read with the key moved; any other goes the affine way.
    const double probe = value != 0.0 ? 1.25 * value : 1e-3;
    const CaseSpec probed = SpecAt(case_text, source_name, solver_names, key, probe);
    const TangentTarget target = FindTangentTarget(key, base_spec, probed);
    if (!BowPartMoved(base_spec, probed).empty()) {
      // A part's bow: the reference geometry's exact derivative (bow_tangent.h).
      AffineParameter p;
      p.key = key;
      p.value = value;
      p.step = value != 0.0 ? 0.25 * value : kZeroBowStep_m;
      try {
        auto derivative = std::make_shared<const BowDerivative>(
            base, base_spec, SpecAt(case_text, source_name, solver_names, key, value + p.step),
            SpecAt(case_text, source_name, solver_names, key, value + 2.0 * p.step), p.step);
        p.shifted = BowTangentSystem(derivative, p.step, t0);
        p.shifted_twice = BowTangentSystem(derivative, 2.0 * p.step, t0);
      } catch (const std::invalid_argument& e) {
        throw NotAffineError(key, "sensitivity parameter " + key + ": " + e.what());
      }
      parameters.push_back(std::move(p));
      continue;
    }
    if (value == 0.0 && target.kind == TangentTarget::Kind::kNone)
      throw InputError(source_name, key, 0,
                       "a non-zero value to differentiate at (the shifted models are built at 1.25 and 1.5 times it)");
    AffineParameter p;
    p.key = key;
    p.value = value;
    // Δ = p/4. For an affine residual the secant is exact whatever Δ is; a quarter of p keeps
    // the difference of the two residuals large against rounding while 1.25 p and 1.5 p stay
    // valid where a key has a bounded range (a key the residual is not affine in is then
    // refused as not affine rather than as out of range).
    p.step = value != 0.0 ? 0.25 * value : ZeroValueStep(target.kind);
    if (target.kind == TangentTarget::Kind::kNone) {
      p.shifted = std::make_unique<const ShotModel>(SpecAt(case_text, source_name, solver_names, key, value + p.step));
      p.shifted_twice =
          std::make_unique<const ShotModel>(SpecAt(case_text, source_name, solver_names, key, value + 2.0 * p.step));
    } else {
      // The base model with θ moved along its exact tangent, Δ and 2Δ (tangent_models.h).
      try {
        p.shifted = TangentModel(base, base_spec, target, p.step, t0);
        p.shifted_twice = TangentModel(base, base_spec, target, 2.0 * p.step, t0);
      } catch (const std::invalid_argument& e) {
        throw NotAffineError(key, "sensitivity parameter " + key + ": " + e.what());
      }
    }
    parameters.push_back(std::move(p));
  }
  // Besides t0, the affinity is checked a little into the run: a load that depends on a key
  // may still be off at t0 (the built-in pressure curve's peak term is g(0) = 0 there).
  const double t_end = NumberAtKey(case_text, source_name, "run.t_end");
  try {
    return std::make_unique<AffineSensitivity>(base, std::move(parameters), t0, method,
                                               std::vector<double>{t0 + 0.125 * t_end, t0 + 0.25 * t_end});
  } catch (const NotAffineError& e) {
    throw NotAffineError(e.key(), std::string(e.what()) +
                                      ". Differentiated exactly: the keys the residual is affine in (E at a given nu, "
                                      "rho, dampings, band stiffness, damping, friction, tilt_stiffness, seat_force, "
                                      "interface stiffnesses, pressure peak and shot_start), a part's nu, a band's "
                                      "tilt[0] / tilt[1], clearance and offset[0] / offset[1], a flexible part's bow "
                                      "amplitude_y / amplitude_z (exact tangents and AD); not the pressure's "
                                      "time_to_peak or the rifling twist");
  }
}

}  // namespace shotdyn
