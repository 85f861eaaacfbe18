#include "models/output/launch_parameters.h"

#include "models/barrel/muzzle_motion.h"
#include "models/output/barrel_channels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "models/shot/diagnostics.h"

namespace shotdyn {
namespace {

struct LineFit {
  double ay = 0, by = 0, az = 0, bz = 0;  // y = ay + by x, z = az + bz x
  double dby = 0, dbz = 0;                // time derivatives of the slopes (from point velocities)
};

/// Least-squares line through `points`; with `velocities` (one per point) also the slopes'
/// time derivatives, the derivative of the fit itself: by = (n Σxy − Σx Σy) / det with
/// det = n Σx² − (Σx)², so ḃy = [n Σ(ẋy + xẏ) − Σẋ Σy − Σx Σẏ − by ḋet] / det and
/// ḋet = 2 (n Σxẋ − Σx Σẋ); likewise for z.
LineFit FitLine(const std::vector<Vec3<double>>& points, const std::vector<Vec3<double>>* velocities = nullptr) {
  double sx = 0, sxx = 0, sy = 0, sxy = 0, sz = 0, sxz = 0;
  const double n = static_cast<double>(points.size());
  for (const auto& p : points) {
    sx += p(0);
    sxx += p(0) * p(0);
    sy += p(1);
    sxy += p(0) * p(1);
    sz += p(2);
    sxz += p(0) * p(2);
  }
  LineFit f;
  const double det = n * sxx - sx * sx;
  if (points.size() < 2 || std::abs(det) <= 1e-300) {
    f.ay = points.empty() ? 0.0 : sy / n;
    f.az = points.empty() ? 0.0 : sz / n;
    return f;
  }
  f.by = (n * sxy - sx * sy) / det;
  f.bz = (n * sxz - sx * sz) / det;
  f.ay = (sy - f.by * sx) / n;
  f.az = (sz - f.bz * sx) / n;
  if (velocities == nullptr) return f;
  double dsx = 0, dsxx = 0, dsy = 0, dsxy = 0, dsz = 0, dsxz = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3<double>& p = points[i];
    const Vec3<double>& v = (*velocities)[i];
    dsx += v(0);
    dsxx += 2 * p(0) * v(0);
    dsy += v(1);
    dsxy += v(0) * p(1) + p(0) * v(1);
    dsz += v(2);
    dsxz += v(0) * p(2) + p(0) * v(2);
  }
  const double ddet = n * dsxx - 2 * sx * dsx;
  f.dby = (n * dsxy - dsx * sy - sx * dsy - f.by * ddet) / det;
  f.dbz = (n * dsxz - dsx * sz - sx * dsz - f.bz * ddet) / det;
  return f;
}

double LargestDeviation(const std::vector<Vec3<double>>& points, const LineFit& f) {
  // Distance from the line, measured perpendicular to it (direction (1, by, bz)).
  const Vec3<double> dir = Vec3<double>(1.0, f.by, f.bz).normalized();
  double worst = 0.0;
  for (const auto& p : points) {
    const Vec3<double> d = p - Vec3<double>(0.0, f.ay, f.az);
    worst = std::max(worst, (d - d.dot(dir) * dir).norm());
  }
  return worst;
}

/// The points of a part that the line fit uses, and their velocities: its nodes, or a rigid
/// part's stations s_L (velocity v + R (ω_L × s_L)).
void ShapePoints(const ShotModel& model, int part, std::span<const double> y, std::vector<Vec3<double>>& out,
                 std::vector<Vec3<double>>& out_velocity) {
  const PartMesh& mesh = model.Parts()[static_cast<size_t>(part)];
  if (mesh.rigid) {
    const int g = model.GlobalNode(part, 0);
    const Vec3<double> p = NodePosition(y, g), v = NodeVelocity(y, g);
    const Mat3<double> r = QuatToMatrix<double>(NodeOrientation(y, g));
    const double* yn = y.data() + kNodeStateSize * g + node_offset::kAngularVelocity;
    const Vec3<double> w_l(yn[0], yn[1], yn[2]);
    for (const auto& s : mesh.shape_points_L) {
      out.push_back(p + r * s);
      out_velocity.push_back(v + r * w_l.cross(s));
    }
    return;
  }
  for (int i = 0; i < mesh.NodeCount(); ++i) {
    out.push_back(NodePosition(y, model.GlobalNode(part, i)));
    out_velocity.push_back(NodeVelocity(y, model.GlobalNode(part, i)));
  }
}

double BaseX(const ShotModel& model, std::span<const double> y) {
  double base = std::numeric_limits<double>::infinity();
  for (size_t p = 0; p < model.Parts().size(); ++p) {
    const PartMesh& mesh = model.Parts()[p];
    const int g = model.GlobalNode(static_cast<int>(p), 0);
    Vec3<double> x = NodePosition(y, g);
    if (mesh.rigid)
      x += QuatToMatrix<double>(NodeOrientation(y, g)) * Vec3<double>(-mesh.nodes[0].station_m, 0, 0);
    base = std::min(base, x(0));
  }
  return base;
}

}  // namespace

LaunchParameters::LaunchParameters(const ShotModel& model) : model_(model) {
  double mass = 0.0;
  for (int g = 0; g < model.NodeCount(); ++g) {
    mass += model.Node(g).mass_kg;
    cg0_x_m_ += model.Node(g).mass_kg * model.Node(g).p0_GN_G(0);
  }
  cg0_x_m_ /= mass;
  for (size_t i = 0; i < model.LoadCount(); ++i) {
    const Load& load = model.LoadAt(i);
    for (int c = 0; c < load.ChannelCount(); ++c) channel_names_.push_back(load.ChannelName(c));
  }
  for (auto& n : BarrelChannelNames(model)) channel_names_.push_back(std::move(n));
}

std::vector<std::string> LaunchParameters::Columns() const {
  std::vector<std::string> c = {"t",
                                "travel_m",
                                "axial_velocity_m_s",
                                "axial_acceleration_m_s2",
                                "bounce_y_m",
                                "bounce_z_m",
                                "bounce_velocity_y_m_s",
                                "bounce_velocity_z_m_s",
                                "pitch_rad",
                                "yaw_rad",
                                "pitch_rate_rad_s",
                                "yaw_rate_rad_s",
                                "pitch_axis_rate_rad_s",
                                "yaw_axis_rate_rad_s",
                                "spin_rate_rad_s",
                                "bend_m",
                                "base_x_m"};
  for (const auto& p : model_.Parts()) c.push_back("bend." + p.name + "_m");
  for (const auto& n : channel_names_) c.push_back(n);
  if (model_.Barrel() != nullptr)
    for (const auto& n : MuzzleMotionColumns()) c.push_back(n);
  return c;
}

std::vector<double> LaunchParameters::Values(const LaunchState& s) const {
  std::vector<double> v = {s.t_s,
                           s.travel_m,
                           s.axial_velocity_m_s,
                           s.axial_acceleration_m_s2,
                           s.bounce_y_m,
                           s.bounce_z_m,
                           s.bounce_velocity_y_m_s,
                           s.bounce_velocity_z_m_s,
                           s.pitch_rad,
                           s.yaw_rad,
                           s.pitch_rate_rad_s,
                           s.yaw_rate_rad_s,
                           s.pitch_axis_rate_rad_s,
                           s.yaw_axis_rate_rad_s,
                           s.spin_rate_rad_s,
                           s.bend_m,
                           s.base_x_m};
  v.insert(v.end(), s.part_bend_m.begin(), s.part_bend_m.end());
  v.insert(v.end(), s.channels.begin(), s.channels.end());
  v.insert(v.end(), s.barrel.begin(), s.barrel.end());
  return v;
}

LaunchState LaunchParameters::Interpolate(const LaunchState& a, const LaunchState& b, double f) const {
  const std::vector<double> va = Values(a), vb = Values(b);
  std::vector<double> v(va.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = va[i] + f * (vb[i] - va[i]);
  LaunchState e = b;
  double* fields[] = {&e.t_s, &e.travel_m, &e.axial_velocity_m_s, &e.axial_acceleration_m_s2, &e.bounce_y_m,
                      &e.bounce_z_m, &e.bounce_velocity_y_m_s, &e.bounce_velocity_z_m_s, &e.pitch_rad, &e.yaw_rad,
                      &e.pitch_rate_rad_s, &e.yaw_rate_rad_s, &e.pitch_axis_rate_rad_s, &e.yaw_axis_rate_rad_s,
                      &e.spin_rate_rad_s, &e.bend_m, &e.base_x_m};
  size_t k = 0;
  for (double* field : fields) *field = v[k++];
  for (double& x : e.part_bend_m) x = v[k++];
  for (double& x : e.channels) x = v[k++];
  for (double& x : e.barrel) x = v[k++];
  return e;
}

LaunchState LaunchParameters::Compute(double t, std::span<const double> y, std::span<const double> yp) const {
  LaunchState s;
  s.t_s = t;
  double mass = 0.0;
  Vec3<double> cg = Vec3<double>::Zero(), momentum = Vec3<double>::Zero(), force = Vec3<double>::Zero();
  for (int g = 0; g < model_.NodeCount(); ++g) {
    const double m = model_.Node(g).mass_kg;
    mass += m;
    cg += m * NodePosition(y, g);
    momentum += m * NodeVelocity(y, g);
    if (!yp.empty()) force += m * NodeVelocity(yp, g);  // m dv/dt, from the velocity block of y'
  }
  cg /= mass;
  // Angular momentum about the CG and the inertia tensor about it, in G.
  Vec3<double> h = Vec3<double>::Zero();
  Mat3<double> inertia = Mat3<double>::Zero();
  for (int g = 0; g < model_.NodeCount(); ++g) {
    const MeshNode& node = model_.Node(g);
    const Vec3<double> d = NodePosition(y, g) - cg;
    const Mat3<double> r = QuatToMatrix<double>(NodeOrientation(y, g));
    const double* yn = y.data() + kNodeStateSize * g + node_offset::kAngularVelocity;
    const Vec3<double> w_l(yn[0], yn[1], yn[2]);
    h += r * node.inertia_L_kg_m2.cwiseProduct(w_l) + d.cross(node.mass_kg * NodeVelocity(y, g));
    inertia += r * node.inertia_L_kg_m2.asDiagonal() * r.transpose() +
               node.mass_kg * (d.squaredNorm() * Mat3<double>::Identity() - d * d.transpose());
  }
  s.travel_m = cg(0) - cg0_x_m_;
  s.axial_velocity_m_s = momentum(0) / mass;
  s.axial_acceleration_m_s2 = force(0) / mass;
  s.bounce_y_m = cg(1);
  s.bounce_z_m = cg(2);
  s.bounce_velocity_y_m_s = momentum(1) / mass;
  s.bounce_velocity_z_m_s = momentum(2) / mass;
  s.pitch_rate_rad_s = h(2) / inertia(2, 2);
  s.yaw_rate_rad_s = h(1) / inertia(1, 1);
  s.spin_rate_rad_s = h(0) / inertia(0, 0);

  std::vector<Vec3<double>> all, all_velocity, part, part_velocity;
  for (size_t p = 0; p < model_.Parts().size(); ++p) {
    part.clear();
    part_velocity.clear();
    ShapePoints(model_, static_cast<int>(p), y, part, part_velocity);
    s.part_bend_m.push_back(LargestDeviation(part, FitLine(part)));
    all.insert(all.end(), part.begin(), part.end());
    all_velocity.insert(all_velocity.end(), part_velocity.begin(), part_velocity.end());
  }
  const LineFit fit = FitLine(all, &all_velocity);
  s.pitch_rad = std::atan(fit.by);
  s.yaw_rad = -std::atan(fit.bz);
  // θ = atan(by), ψ = −atan(bz): the rates of the fitted line itself.
  s.pitch_axis_rate_rad_s = fit.dby / (1 + fit.by * fit.by);
  s.yaw_axis_rate_rad_s = -fit.dbz / (1 + fit.bz * fit.bz);
  s.bend_m = LargestDeviation(all, fit);
  s.base_x_m = BaseX(model_, y);

  std::array<NodeKinematics<double>, kMaxLoadNodes> x;
  for (size_t i = 0; i < model_.LoadCount(); ++i) {
    const Load& load = model_.LoadAt(i);
    if (load.ChannelCount() == 0) continue;
    const size_t k = load.Nodes().size();
    model_.GatherLoadState(load, y, std::span(x.data(), k));
    const size_t first = s.channels.size();
    s.channels.resize(first + static_cast<size_t>(load.ChannelCount()));
    load.Channels(t, std::span<const NodeKinematics<double>>(x.data(), k),
                  std::span(s.channels.data() + first, static_cast<size_t>(load.ChannelCount())));
  }
  AppendBarrelChannelValues(model_, t, y, s.channels);
  if (model_.Barrel() != nullptr) s.barrel = MuzzleMotionValues(ComputeMuzzleMotion(model_, y));
  return s;
}

}  // namespace shotdyn
