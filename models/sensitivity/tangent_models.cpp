#include "models/sensitivity/tangent_models.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "models/contact/band_contact.h"
#include "models/loads/rifling_coupling.h"
#include "models/sensitivity/band_clearance_derivative.h"
#include "models/sensitivity/band_offset_derivative.h"
#include "models/sensitivity/started_tangent_system.h"
#include "models/shot/beam_contribution.h"
#include "models/shot/load_contribution.h"
#include "models/shot/shot_model.h"
#include "models/shot/shot_model_builder.h"

namespace shotdyn {
namespace {

/// The last segment of a dotted key without its index: "tilt" of "band.front.tilt[1]".
std::string LastName(const std::string& key, int* index) {
  std::string last = key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
  *index = -1;
  if (const size_t open = last.find('['); open != std::string::npos) {
    *index = std::atoi(last.c_str() + open + 1);
    last.resize(open);
  } else if (!last.empty() && std::isdigit(static_cast<unsigned char>(last[0]))) {
    // "band.front.tilt.1": the index as a segment of its own.
    *index = std::atoi(last.c_str());
    const std::string head = key.substr(0, key.find_last_of('.'));
    last = head.substr(head.find_last_of('.') == std::string::npos ? 0 : head.find_last_of('.') + 1);
  }
  return last;
}

/// Where `target` is in c.contributions (by identity).
size_t ContributionIndex(const ShotModelContents& c, const Contribution* target) {
  for (size_t i = 0; i < c.contributions.size(); ++i)
    if (c.contributions[i].get() == target) return i;
  throw std::logic_error("a contribution in the model's views is not among its contributions");
}

void ShiftElements(const CaseSpec& spec, const std::string& part_name, double step, ShotModelContents& c) {
  const ShotMesh& mesh = c.mesh;
  const PartSpec* part = nullptr;
  for (const PartSpec& p : spec.parts)
    if (p.name == part_name) part = &p;
  if (part == nullptr) throw std::invalid_argument("no part named '" + part_name + "'");
  // ν exactly as MakeElementStiffness recovers it from E and G.
  const double nu = part->material.youngs_modulus_pa / (2.0 * part->material.shear_modulus_pa) - 1.0;
  int shifted = 0;
  for (const BeamContribution*& beam : c.views.beams) {  // the shot's elements only
    const int p = mesh.PartOfNode(beam->NodeA());
    const PartMesh& pm = mesh.Parts()[static_cast<size_t>(p)];
    if (pm.name != part_name) continue;
    const int e = beam->NodeA() - mesh.GlobalNode(p, 0);
    BeamElementData data = beam->Data();
    data.k_local += step * LocalStiffnessPoissonDerivative(data.stiffness, pm.element_sections[static_cast<size_t>(e)], nu);
    auto replacement = std::make_unique<BeamContribution>(beam->Name(), data, beam->NodeA(), beam->NodeB(),
                                                          beam->Damped(), beam->RatesInResidual());
    const size_t at = ContributionIndex(c, beam);
    beam = replacement.get();
    c.contributions[at] = std::move(replacement);
    ++shifted;
  }
  if (shifted == 0)
    throw std::invalid_argument("part '" + part_name + "' has no beam elements (a rigid part): its Poisson ratio does "
                                "not enter the model");
}

/// The case's band `name` (names are unique: the case reader checks).
const BandSpec& BandNamed(const CaseSpec& spec, const std::string& name) {
  for (const BandSpec& b : spec.bands)
    if (b.name == name) return b;
  throw std::invalid_argument("no band named '" + name + "'");
}

void ShiftBandAxis(const CaseSpec& spec, const TangentTarget& target, double step, ShotModelContents& c) {
  const BandSpec* band = &BandNamed(spec, target.name);
  for (size_t k = 0; k < c.views.bands.size(); ++k) {
    const BandContact* old = c.views.bands[k];
    if (old->Params().name != target.name) continue;
    BandContactParams params = old->Params();
    params.axis_L += step * BandAxisDerivative(band->tilt_y_rad, band->tilt_z_rad, target.component);
    auto replacement = std::make_unique<BandContact>(std::move(params), c.mesh.GetBore());
    for (const Load*& l : c.views.loads)
      if (l == old) l = replacement.get();
    c.views.bands[k] = replacement.get();
    auto contribution = std::make_unique<LoadContribution>(std::move(replacement));
    const size_t at = ContributionIndex(c, c.views.band_contributions[k]);
    c.views.band_contributions[k] = contribution.get();
    c.contributions[at] = std::move(contribution);
    return;
  }
  throw std::invalid_argument("band '" + target.name +
                              "' is not a band against the rigid bore (with a [barrel] its tilt is not differentiated)");
}

void AddClearanceDerivative(const CaseSpec& spec, const TangentTarget& target, double step, ShotModelContents& c) {
  const BandSpec* band = &BandNamed(spec, target.name);
  for (const BandContact* view : c.views.bands) {
    if (view->Params().name != target.name) continue;
    c.contributions.push_back(std::make_unique<LoadContribution>(std::make_unique<BandClearanceDerivative>(
        view->Params(), c.mesh.GetBore(), step, !(band->band_radius_m > 0.0))));
    return;
  }
  throw std::invalid_argument("band '" + target.name +
                              "' is not a band against the rigid bore (with a [barrel] its clearance is not "
                              "differentiated)");
}

void AddOffsetDerivative(const CaseSpec& spec, const TangentTarget& target, double step, ShotModelContents& c) {
  (void)BandNamed(spec, target.name);
  for (const BandContact* view : c.views.bands) {
    if (view->Params().name != target.name) continue;
    std::optional<RiflingCoupling> rifling;
    if (c.views.rifling != nullptr && c.views.rifling->Band() == target.name) rifling = *c.views.rifling;
    c.contributions.push_back(std::make_unique<LoadContribution>(
        std::make_unique<BandOffsetDerivative>(*view, std::move(rifling), target.component, step)));
    return;
  }
  throw std::invalid_argument("band '" + target.name +
                              "' is not a band against the rigid bore (with a [barrel] its offset is not "
                              "differentiated)");
}

/// The offset also moves the initial state where the band is seated (ShotModel::SeatingShift
/// averages the seated bands' centres): s0 = (y0(p + Δ) − y0(p)) / Δ, the secant of the
/// shot's initial state, which is affine in the offset (the shift is linear in the centres,
/// the velocities in the shift); AffineSensitivity checks that affinity at 2Δ.
std::vector<double> OffsetInitialSensitivity(const ShotModel& base, const CaseSpec& spec, const TangentTarget& target,
                                             double step, double t0) {
  CaseSpec moved = spec;
  for (BandSpec& b : moved.bands)
    if (b.name == target.name) (target.component == 0 ? b.offset_y_m : b.offset_z_m) += step;
  const ShotModel at_step(moved);
  const auto n = static_cast<size_t>(base.Size());
  std::vector<double> y0(n), yp0(n), y1(n), yp1(n), s0(n);
  base.InitialState(t0, y0, yp0);
  at_step.InitialState(t0, y1, yp1);
  for (size_t j = 0; j < n; ++j) s0[j] = (y1[j] - y0[j]) / step;
  return s0;
}

}  // namespace

TangentTarget FindTangentTarget(const std::string& key, const CaseSpec& base, const CaseSpec& moved) {
  int index = -1;
  const std::string last = LastName(key, &index);
  TangentTarget target;
  if (last == "nu") {
    for (size_t i = 0; i < base.parts.size() && i < moved.parts.size(); ++i)
      if (base.parts[i].material.shear_modulus_pa != moved.parts[i].material.shear_modulus_pa &&
          base.parts[i].material.youngs_modulus_pa == moved.parts[i].material.youngs_modulus_pa) {
        target.kind = TangentTarget::Kind::kPoissonRatio;
        target.name = base.parts[i].name;
      }
  } else if (last == "clearance") {
    for (size_t i = 0; i < base.bands.size() && i < moved.bands.size(); ++i)
      if (base.bands[i].clearance_m != moved.bands[i].clearance_m) {
        target.kind = TangentTarget::Kind::kBandClearance;
        target.name = base.bands[i].name;
      }
  } else if (last == "offset" && (index == 0 || index == 1)) {
    for (size_t i = 0; i < base.bands.size() && i < moved.bands.size(); ++i)
      if ((index == 0 ? base.bands[i].offset_y_m != moved.bands[i].offset_y_m
                      : base.bands[i].offset_z_m != moved.bands[i].offset_z_m)) {
        target.kind = TangentTarget::Kind::kBandOffset;
        target.name = base.bands[i].name;
        target.component = index;
      }
  } else if (last == "tilt" && (index == 0 || index == 1)) {
    for (size_t i = 0; i < base.bands.size() && i < moved.bands.size(); ++i)
      if ((index == 0 ? base.bands[i].tilt_y_rad != moved.bands[i].tilt_y_rad
                      : base.bands[i].tilt_z_rad != moved.bands[i].tilt_z_rad)) {
        target.kind = TangentTarget::Kind::kBandTilt;
        target.name = base.bands[i].name;
        target.component = index;
      }
  }
  return target;
}

std::unique_ptr<const DaeSystem> TangentModel(const ShotModel& base, const CaseSpec& spec, const TangentTarget& target,
                                              double step, double t0) {
  ShotModelContents contents = BuildShotModel(spec);
  switch (target.kind) {
    case TangentTarget::Kind::kPoissonRatio: ShiftElements(spec, target.name, step, contents); break;
    case TangentTarget::Kind::kBandTilt: ShiftBandAxis(spec, target, step, contents); break;
    case TangentTarget::Kind::kBandClearance: AddClearanceDerivative(spec, target, step, contents); break;
    case TangentTarget::Kind::kBandOffset: {
      AddOffsetDerivative(spec, target, step, contents);
      return StartedTangentModel(base, std::make_unique<const ShotModel>(std::move(contents)),
                                 OffsetInitialSensitivity(base, spec, target, step, t0), step, t0);
    }
    case TangentTarget::Kind::kNone: throw std::logic_error("TangentModel: no tangent target");
  }
  return std::make_unique<const ShotModel>(std::move(contents));
}

LocalStiffness LocalStiffnessPoissonDerivative(const ElementStiffness& s, const TubeSection& section, double nu) {
  const double l = s.length_m;
  // G = E / (2(1+ν)): dG/dν = −G/(1+ν).
  const double dkt = -s.gj_n_m2 / (l * (1.0 + nu));
  const double m = section.inner_diameter_m / section.outer_diameter_m;
  const double m2 = m * m, a = (1.0 + m2) * (1.0 + m2);
  const double dphi = s.phi * (6.0 * a + 12.0 * m2) / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2);
  // d/dΦ of EI(4+Φ)/(l(1+Φ)) and of EI(2−Φ)/(l(1+Φ)): both −3EI/(l(1+Φ)²).
  const double d_bend = -3.0 * s.ei_n_m2 / (l * (1.0 + s.phi) * (1.0 + s.phi)) * dphi;
  return LocalStiffnessOfEntries(0.0, dkt, d_bend, d_bend);  // EA does not depend on ν
}

Vec3<double> BandAxis(double ty, double tz) {
  return {std::cos(ty) * std::cos(tz), std::cos(ty) * std::sin(tz), -std::sin(ty)};
}

Vec3<double> BandAxisDerivative(double ty, double tz, int component) {
  if (component == 0) return {-std::sin(ty) * std::cos(tz), -std::sin(ty) * std::sin(tz), -std::cos(ty)};
  return {-std::cos(ty) * std::sin(tz), std::cos(ty) * std::cos(tz), 0.0};
}

}  // namespace shotdyn
