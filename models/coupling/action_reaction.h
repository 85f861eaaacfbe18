#pragma once
// A wrench between the shot and the barrel: the force f_G and moment m_G on the shot at its
// material point c (kinematics pt), and the reaction on the barrel element under it (station
// st, its point r): −f at r with −m − (c − r) × f, so that the pair has zero net force and
// moment. Each side is shared onto its element's two nodes by virtual work; `out` is shot a,
// shot b, barrel a, barrel b. Templated on the scalar (double or AD), as its callers'
// kernels (band_barrel_contact, rifling_barrel_coupling).

#include <array>

#include "models/coupling/moving_station.h"
#include "models/loads/material_point.h"

namespace shotdyn {

template <class S>
void AddActionAndReaction(const MaterialPoint& point, const std::array<NodeKinematics<S>, 4>& x, const BodyPoint<S>& pt,
                          const BeamStation<S>& st, const Vec3<S>& f_G, const Vec3<S>& m_G,
                          std::array<NodeWrench<S>, 4>& out) {
  std::array<NodeWrench<S>, 2> shot{}, barrel{};
  AddAtMaterialPoint<S>(shot, point, x[0], x[1], pt, f_G, m_G);
  const Vec3<S> f_r = -f_G;
  const Vec3<S> m_r = -m_G + (pt.r_G - st.r_G).cross(f_r);
  AddAtBeamStation<S>(barrel, x[2], x[3], st, f_r, m_r);
  out = {shot[0], shot[1], barrel[0], barrel[1]};
}

}  // namespace shotdyn
