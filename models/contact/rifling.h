#pragma once
// Rifling twist as the grooves impose it: spin rate k(x) v_x with k the twist rate
// [rad/m] at the band's axial position, constant or progressive (linear in k from the
// origin to the muzzle).

#include <numbers>

#include "lib/io/case_spec.h"
#include "models/loads/smooth.h"

namespace shotdyn {

struct TwistLaw {
  double k_origin_rad_m = 0.0;  ///< twist rate at the bore origin
  double k_muzzle_rad_m = 0.0;  ///< at the muzzle
  double origin_x_m = 0.0, muzzle_x_m = 1.0;

  static TwistLaw FromSpec(const RiflingSpec& rifling, const BoreSpec& bore) {
    TwistLaw law;
    const double calibre = 2.0 * bore.radius_m;
    if (rifling.type == RiflingSpec::Type::kSmooth || rifling.twist_calibres <= 0.0) return law;
    law.k_muzzle_rad_m = 2.0 * std::numbers::pi / (rifling.twist_calibres * calibre);
    law.k_origin_rad_m = rifling.twist_start_calibres > 0.0
                             ? 2.0 * std::numbers::pi / (rifling.twist_start_calibres * calibre)
                             : law.k_muzzle_rad_m;
    law.origin_x_m = bore.origin_x_m;
    law.muzzle_x_m = bore.muzzle_x_m;
    return law;
  }

  /// k(x) [rad/m], held at its end values outside the bore.
  template <class S>
  S Rate(const S& x) const {
    const double xv = ValueOf(x);
    const double span = muzzle_x_m - origin_x_m;
    const double slope = (k_muzzle_rad_m - k_origin_rad_m) / span;
    if (xv <= origin_x_m) return S(k_origin_rad_m);
    if (xv >= muzzle_x_m) return S(k_muzzle_rad_m);
    return LiftScalar(x, k_origin_rad_m + slope * (xv - origin_x_m), slope);
  }
};

}  // namespace shotdyn
