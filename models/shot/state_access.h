#pragma once
// Reading node blocks out of the global state y (layout: contribution.h, docs/architecture.md
// "State layout"), shared by the contributions and the model's queries.

#include <span>

#include "models/beam/beam_element.h"
#include "models/loads/load.h"
#include "models/shot/contribution.h"

namespace shotdyn {

[[nodiscard]] inline Vec3<double> NodeVec3(std::span<const double> y, int node, int block) {
  const double* p = y.data() + kNodeStateSize * node + block;
  return {p[0], p[1], p[2]};
}

[[nodiscard]] inline Quat<double> NodeQuat(std::span<const double> y, int node) {
  const double* p = y.data() + kNodeStateSize * node + node_offset::kOrientation;
  return {p[0], p[1], p[2], p[3]};
}

[[nodiscard]] inline NodeKinematics<double> GatherNode(std::span<const double> y, int node) {
  namespace off = node_offset;
  return {NodeVec3(y, node, off::kPosition), NodeVec3(y, node, off::kVelocity), NodeQuat(y, node),
          NodeVec3(y, node, off::kAngularVelocity)};
}

/// Element state [p_a, p_b, q_a, q_b] (models/beam/beam_element.h).
[[nodiscard]] inline ElementState GatherElementState(std::span<const double> y, int a, int b) {
  namespace off = node_offset;
  ElementState s;
  const double* ya = y.data() + kNodeStateSize * a;
  const double* yb = y.data() + kNodeStateSize * b;
  for (int k = 0; k < 3; ++k) {
    s(k) = ya[off::kPosition + k];
    s(3 + k) = yb[off::kPosition + k];
  }
  for (int k = 0; k < 4; ++k) {
    s(6 + k) = ya[off::kOrientation + k];
    s(10 + k) = yb[off::kOrientation + k];
  }
  return s;
}

/// Element rates [v_a, v_b, ω_a, ω_b] (the stiffness-proportional damping's input).
[[nodiscard]] inline ElementRates GatherElementRates(std::span<const double> y, int a, int b) {
  namespace off = node_offset;
  ElementRates r;
  const double* ya = y.data() + kNodeStateSize * a;
  const double* yb = y.data() + kNodeStateSize * b;
  for (int k = 0; k < 3; ++k) {
    r(k) = ya[off::kVelocity + k];
    r(3 + k) = yb[off::kVelocity + k];
    r(6 + k) = ya[off::kAngularVelocity + k];
    r(9 + k) = yb[off::kAngularVelocity + k];
  }
  return r;
}

}  // namespace shotdyn
