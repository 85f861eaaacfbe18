#include "models/beam/section.h"

#include <numbers>

namespace shotdyn {

double TubeSection::Area_m2() const {
  return std::numbers::pi / 4.0 * (outer_diameter_m * outer_diameter_m - inner_diameter_m * inner_diameter_m);
}

double TubeSection::SecondMoment_m4() const {
  const double o2 = outer_diameter_m * outer_diameter_m, i2 = inner_diameter_m * inner_diameter_m;
  return std::numbers::pi / 64.0 * (o2 * o2 - i2 * i2);
}

double TubeSection::PolarMoment_m4() const { return 2.0 * SecondMoment_m4(); }

double TubeSection::ShearCoefficient(double nu) const {
  const double m = inner_diameter_m / outer_diameter_m;
  const double m2 = m * m, a = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2);
}

ElementStiffness MakeElementStiffness(const TubeSection& s, double e, double g, double l) {
  const double nu = e / (2.0 * g) - 1.0;
  ElementStiffness k;
  k.length_m = l;
  k.ea_n = e * s.Area_m2();
  k.gj_n_m2 = g * s.PolarMoment_m4();
  k.ei_n_m2 = e * s.SecondMoment_m4();
  k.phi = 12.0 * k.ei_n_m2 / (s.ShearCoefficient(nu) * g * s.Area_m2() * l * l);
  return k;
}

}  // namespace shotdyn
