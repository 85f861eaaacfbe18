#include "models/output/recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lib/io/output_dir.h"
#include "models/output/barrel_snapshot.h"
#include "models/output/vtk_snapshot.h"

namespace shotdyn {

Recorder::Recorder(const ShotModel& model, RecorderOptions options)
    : model_(model), options_(std::move(options)), launch_(model), onsets_(launch_.ChannelNames()) {
  if (!options_.launch_csv.empty()) launch_csv_ = std::make_unique<CsvWriter>(options_.launch_csv, launch_.Columns());
  std::sort(options_.snapshot_times_s.begin(), options_.snapshot_times_s.end());
  columns_ = {"t",        "spin_angle_rad", "spin_rate_rad_s", "kinetic_energy_j", "potential_energy_j",
              "total_energy_j", "linear_momentum_x", "linear_momentum_y", "linear_momentum_z",
              "angular_momentum_x", "angular_momentum_y", "angular_momentum_z", "cg_y_m", "cg_z_m",
              "quaternion_drift"};
  for (int g : options_.history_nodes) {
    const std::string l = model_.NodeLabel(g);
    for (const char* c : {".y_m", ".z_m", ".y_s_m", ".z_s_m", ".vy_m_s", ".vz_m_s", ".spin_rate_rad_s"})
      columns_.push_back(l + c);
    NodeResult nr;
    nr.node = g;
    nr.label = l;
    results_.nodes.push_back(nr);
  }
  if (!options_.history_csv.empty()) history_ = std::make_unique<CsvWriter>(options_.history_csv, columns_);
  row_.resize(columns_.size());
}

Recorder::~Recorder() = default;

void Recorder::Observe(double t, std::span<const double> y, std::span<const double> yp) {
  const LaunchState ls = launch_.Compute(t, y, yp);
  if (launch_csv_) launch_csv_->WriteRow(launch_.Values(ls));
  if (const auto& bore = model_.GetBore(); bore && results_.outputs > 0 && !results_.shot_exited &&
                                          ls.base_x_m >= bore->MuzzleX_m()) {
    // Between the previous output and this one the base crossed the muzzle plane.
    const LaunchState& a = results_.last_launch;
    const double f = std::clamp((bore->MuzzleX_m() - a.base_x_m) / (ls.base_x_m - a.base_x_m), 0.0, 1.0);
    results_.at_exit = launch_.Interpolate(a, ls, f);
    results_.shot_exited = true;
  }
  if (!results_.shot_exited) results_.max_bend_m = std::max(results_.max_bend_m, ls.bend_m);
  onsets_.Observe(t, ls.channels, !results_.shot_exited);
  results_.band_onsets = onsets_.Onsets();
  results_.last_launch = ls;
  if (results_.shot_exited && options_.stop_at_shot_exit && t >= results_.at_exit.t_s + options_.after_exit_s) done_ = true;

  const ShotInvariants inv = ComputeInvariants(model_, y);
  const int ref = model_.SpinReferenceNode();
  const double raw = NodeSpinAngle(model_, y, ref);
  if (results_.outputs == 0) {
    results_.initial = inv;
    spin_angle_unwrapped_ = raw;
  } else {
    double d = raw - last_raw_angle_;
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    spin_angle_unwrapped_ += d;
  }
  last_raw_angle_ = raw;
  const double spin_rate = NodeSpinRate(y, ref);
  const Mat3<double> t_s = SpinAxes(spin_angle_unwrapped_);

  size_t c = 0;
  for (double v : {t, spin_angle_unwrapped_, spin_rate, inv.kinetic_energy_j, inv.potential_energy_j,
                   inv.TotalEnergy_j(), inv.linear_momentum_G(0), inv.linear_momentum_G(1),
                   inv.linear_momentum_G(2), inv.angular_momentum_G(0), inv.angular_momentum_G(1),
                   inv.angular_momentum_G(2), inv.cg_G(1), inv.cg_G(2), inv.max_quaternion_drift})
    row_[c++] = v;
  for (size_t k = 0; k < options_.history_nodes.size(); ++k) {
    const int g = options_.history_nodes[k];
    const Vec3<double> p = NodePosition(y, g), v = NodeVelocity(y, g);
    const Vec3<double> p_s = t_s.transpose() * p;  // position in the spin axes S (eq. 11)
    for (double val : {p(1), p(2), p_s(1), p_s(2), v(1), v(2), NodeSpinRate(y, g)}) row_[c++] = val;
    NodeResult& nr = results_.nodes[k];
    nr.max_radial_offset_m = std::max(nr.max_radial_offset_m, std::hypot(p(1), p(2)));
    nr.final_y_m = p(1);
    nr.final_z_m = p(2);
  }
  if (history_) history_->WriteRow(row_);

  // Running results.
  const double e0 = results_.initial.TotalEnergy_j();
  const double h0 = results_.initial.angular_momentum_G(0);
  if (std::abs(e0) > 0) results_.max_energy_error_rel = std::max(results_.max_energy_error_rel, std::abs(inv.TotalEnergy_j() - e0) / std::abs(e0));
  if (std::abs(h0) > 0)
    results_.max_angular_momentum_x_error_rel =
        std::max(results_.max_angular_momentum_x_error_rel, std::abs(inv.angular_momentum_G(0) - h0) / std::abs(h0));
  results_.max_linear_momentum_error =
      std::max(results_.max_linear_momentum_error, (inv.linear_momentum_G - results_.initial.linear_momentum_G).norm());
  results_.max_quaternion_drift = std::max(results_.max_quaternion_drift, inv.max_quaternion_drift);
  if (results_.outputs == 0) {
    results_.spin_rate_initial_rad_s = results_.spin_rate_min_rad_s = results_.spin_rate_max_rad_s = spin_rate;
  }
  results_.spin_rate_min_rad_s = std::min(results_.spin_rate_min_rad_s, spin_rate);
  results_.spin_rate_max_rad_s = std::max(results_.spin_rate_max_rad_s, spin_rate);
  results_.spin_rate_final_rad_s = spin_rate;
  results_.final = inv;
  results_.t_final_s = t;
  ++results_.outputs;

  // Snapshots at requested times (the run puts them on the output grid).
  const double eps = 1e-9 * std::max(1.0, std::abs(t));
  while (next_snapshot_ < options_.snapshot_times_s.size() && options_.snapshot_times_s[next_snapshot_] <= t + eps) {
    if (std::abs(options_.snapshot_times_s[next_snapshot_] - t) <= eps) {
      WriteSnapshot(t, y, next_snapshot_);
      WriteParaViewFrame(t, y, next_snapshot_);
    }
    ++next_snapshot_;
  }
}

void Recorder::WriteSnapshot(double t, std::span<const double> y, size_t index) {
  if (options_.snapshot_dir.empty()) return;
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%03zu.csv", index);
  CsvWriter w(options_.snapshot_dir / name,
              {"t", "part", "node", "station_m", "x_m", "y_m", "z_m", "y_s_m", "z_s_m", "vx_m_s", "vy_m_s", "vz_m_s",
               "spin_rate_rad_s"});
  const Mat3<double> t_s = SpinAxes(spin_angle_unwrapped_);
  for (int g = 0; g < model_.NodeCount(); ++g) {
    const int part = model_.PartOfNode(g);
    const Vec3<double> p = NodePosition(y, g), v = NodeVelocity(y, g), p_s = t_s.transpose() * p;
    w.WriteRow({t, static_cast<double>(part), static_cast<double>(g - model_.GlobalNode(part, 0)),
                model_.Node(g).station_m, p(0), p(1), p(2), p_s(1), p_s(2), v(0), v(1), v(2), NodeSpinRate(y, g)});
  }
  w.Close();
  if (model_.Barrel() == nullptr) return;
  std::snprintf(name, sizeof name, "barrel_%03zu.csv", index);
  CsvWriter b(options_.snapshot_dir / name, BarrelShapeColumns());
  for (const BarrelNodeShape& n : ComputeBarrelShape(model_, y)) b.WriteRow(BarrelShapeRow(t, n));
  b.Close();
}

void Recorder::WriteParaViewFrame(double t, std::span<const double> y, size_t index) {
  if (options_.paraview_dir.empty()) return;
  char name[64];
  std::snprintf(name, sizeof name, "shot_%03zu.vtu", index);
  WriteTextFileAtomically(options_.paraview_dir / name, VtuText(ShotGrid(model_, t, y, SpinAxes(spin_angle_unwrapped_))));
  paraview_frames_.push_back({t, 0, name});
  if (const auto& bore = model_.GetBore()) {
    std::snprintf(name, sizeof name, "bore_%03zu.vtu", index);
    WriteTextFileAtomically(options_.paraview_dir / name, VtuText(BoreGrid(*bore, t)));
    paraview_frames_.push_back({t, 1, name});
  }
  if (model_.Barrel() != nullptr) {
    std::snprintf(name, sizeof name, "barrel_%03zu.vtu", index);
    WriteTextFileAtomically(options_.paraview_dir / name, VtuText(BarrelGrid(model_, y)));
    paraview_frames_.push_back({t, 2, name});
  }
}

void Recorder::Close() {
  if (history_) history_->Close();
  if (launch_csv_) launch_csv_->Close();
  if (!options_.paraview_dir.empty())
    WriteTextFileAtomically(options_.paraview_dir / "run.pvd", PvdText(paraview_frames_));
}

}  // namespace shotdyn
