#pragma once
// The shot and the bore at one snapshot as VTK polyline grids (lib/io/vtk_xml.h),
// for ParaView (`output.paraview`): points at the nodes' positions in G, with the
// per-node fields a user colours, warps or tubes by.

#include <span>

#include "lib/io/vtk_xml.h"
#include "lib/math/rotation.h"
#include "models/contact/bore.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

/// One cell per part: a polyline of its nodes, rear to front (a rigid part's one node as
/// a vertex). Point data, per node:
///   displacement_G_m   (0, y − y_c, z − z_c): from the bore centreline at the node's x and
///                      time t, in gun axes G (no bore: from the x_G axis), so ParaView's
///                      Warp By Vector magnifies the departure from the bore;
///   displacement_S_m   the same vector in the spin axes S (R_GS, paper eq. 11);
///   velocity_G_m_s     v_GN_G;
///   spin_rate_rad_s    the node's spin rate ω_x in its own axes;
///   section_radius_m   the outer radius of the section there (at a node between two
///                      sections, the larger; a rigid part's vertex: 0), for a Tube filter
///                      by absolute scalar;
///   part_id            the part's index in case order; node (index in the part) and
///   station_m          (its arc station from the part's rear end).
[[nodiscard]] VtkPolylineGrid ShotGrid(const ShotModel& model, double t, std::span<const double> y,
                                       const Mat3<double>& R_GS);

/// The bore centreline at time t as one polyline through Bore::StraightBetween_m, with
/// section_radius_m = the bore radius.
[[nodiscard]] VtkPolylineGrid BoreGrid(const Bore& bore, double t);

/// With a [barrel]: the barrel at state y as one polyline of its nodes, breech to muzzle
/// (models/output/barrel_snapshot.h). Point data, per node: displacement_G_m (from its
/// stress-free place, so Warp By Vector magnifies the droop and whip), velocity_G_m_s,
/// section_radius_m (outer, for a Tube filter), bore_radius_m, node, station_m.
[[nodiscard]] VtkPolylineGrid BarrelGrid(const ShotModel& model, std::span<const double> y);

}  // namespace shotdyn
