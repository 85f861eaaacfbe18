#pragma once
// Test tool: small cases built in code (no TOML), for model and solver tests.

#include "lib/io/case_spec.h"

namespace shotdyn::testing {

/// A steel rod (E 210 GPa, ν 0.3, ρ 7850), `length` long, `diameter` solid,
/// `elements` elements, with an optional half-sine bow in y.
inline CaseSpec RodCase(int elements, double length = 1.0, double diameter = 0.01, double bow_y = 0.0) {
  CaseSpec c;
  c.source = "<test>";
  c.title = "test rod";
  c.run.t_end_s = 1.0;
  PartSpec p;
  p.name = "rod";
  p.elements = elements;
  p.material.youngs_modulus_pa = 210e9;
  p.material.shear_modulus_pa = 210e9 / (2 * 1.3);
  p.material.density_kg_m3 = 7850;
  p.sections.push_back({length, diameter, 0.0});
  if (bow_y != 0.0) {
    p.bow.shape = BowSpec::Shape::kHalfSine;
    p.bow.amplitude_y_m = bow_y;
  }
  c.parts.push_back(p);
  return c;
}

inline NodeRef NodeAt(int node) {
  NodeRef r;
  r.part = "rod";
  r.node = node;
  return r;
}

inline PinSpec Pin(int node, PinSpec::Mode mode, PinSpec::Method method) {
  PinSpec p;
  p.at = NodeAt(node);
  p.mode = mode;
  p.method = method;
  return p;
}

}  // namespace shotdyn::testing
