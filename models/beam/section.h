#pragma once
// Properties of a hollow or solid circular tube section and of a beam element
// made of it: axial, torsional, bending and Timoshenko shear parameters.

namespace shotdyn {

struct TubeSection {
  double outer_diameter_m = 0.0;
  double inner_diameter_m = 0.0;

  [[nodiscard]] double Area_m2() const;            ///< A = π (d_o² − d_i²) / 4
  [[nodiscard]] double SecondMoment_m4() const;    ///< I = π (d_o⁴ − d_i⁴) / 64 (about a diameter)
  [[nodiscard]] double PolarMoment_m4() const;     ///< J = 2 I (circular: torsion constant = polar moment)
  /// Timoshenko shear coefficient κ of a circular tube (Cowper 1966):
  /// κ = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν) m²], m = d_i/d_o; solid: 6(1+ν)/(7+6ν).
  [[nodiscard]] double ShearCoefficient(double poisson) const;
};

/// Elastic constants of one two-node element of reference length l0.
struct ElementStiffness {
  double length_m = 0.0;     ///< reference chord length l0
  double ea_n = 0.0;         ///< E A
  double gj_n_m2 = 0.0;      ///< G J
  double ei_n_m2 = 0.0;      ///< E I (same about both transverse axes: circular section)
  double phi = 0.0;          ///< Φ = 12 E I / (κ G A l0²), shear flexibility (0 = Euler–Bernoulli)
};

[[nodiscard]] ElementStiffness MakeElementStiffness(const TubeSection& section, double youngs_modulus_pa,
                                                    double shear_modulus_pa, double length_m);

}  // namespace shotdyn
