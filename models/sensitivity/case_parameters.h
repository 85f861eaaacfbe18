#pragma once
// Sensitivity parameters named by case keys (`part.rod.material.E`, `part[0].material.rho`,
// the pressure scale, ...): each is differentiated exactly through the model's own residual
// by AffineSensitivity (lib/dae/affine_sensitivity.h), with copies of the model built from
// the case with the key's value p set to 1.25 p and 1.5 p (the second only checks that the
// residual is affine in the key; a key that is not is refused). A part's Poisson ratio and a
// band's tilt angles, which the residual is not affine in, are differentiated through exact
// tangents of the internal quantities it is affine in (tangent_models.h).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lib/dae/affine_sensitivity.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

/// `source_name`: the case file's path (its relative CSV tables are resolved against its
/// folder) or a name for messages (then against the current directory).
/// Throws InputError (file `source_name`, the key) for a key the case does not have, a
/// value that is not a number or is zero, a shifted value the case does not accept (a count
/// such as `elements` is then not an integer); NotAffineError for a key
/// the residual is not affine in.
[[nodiscard]] std::unique_ptr<AffineSensitivity> MakeCaseSensitivity(const ShotModel& base, std::string_view case_text,
                                                                      const std::string& source_name,
                                                                      const std::vector<std::string>& solver_names,
                                                                      const std::vector<std::string>& keys, double t0,
                                                                      JacobianActionMethod method = JacobianActionMethod::kCentralDifference);

}  // namespace shotdyn
