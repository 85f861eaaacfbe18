#pragma once
// Recorder: observes the solution at each output time and derives what the user
// sees — time histories (chosen nodes' displacements in G and in the spin axes
// S, spin of the reference node, energies, momenta, quaternion drift) and
// node-by-node snapshots — and keeps the run's key results.

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lib/io/csv_writer.h"
#include "lib/io/vtk_xml.h"
#include "models/energy/energy_balance.h"
#include "models/output/contact_onsets.h"
#include "models/output/launch_parameters.h"
#include "models/shot/diagnostics.h"
#include "models/shot/shot_model.h"

namespace shotdyn {

struct RecorderOptions {
  std::vector<int> history_nodes;     ///< global node indices
  std::vector<double> snapshot_times_s;
  std::filesystem::path history_csv;  ///< where the time history goes ("" = keep in memory only)
  /// Where snapshot_<k>.csv files go ("" = none); with a [barrel] also barrel_<k>.csv, the
  /// barrel's nodes (models/output/barrel_snapshot.h).
  std::filesystem::path snapshot_dir;
  /// Where the ParaView files go ("" = none): shot_<k>.vtu (and bore_<k>.vtu with a bore,
  /// barrel_<k>.vtu with a [barrel]) at each snapshot, and on Close() run.pvd listing them by
  /// time, parts 0, 1, 2 (models/output/vtk_snapshot.h).
  std::filesystem::path paraview_dir;
  std::filesystem::path launch_csv;   ///< launch-parameter history ("" = in memory only)
  /// With a bore: stop once the base has passed the muzzle and `after_exit_s` more.
  bool stop_at_shot_exit = true;
  double after_exit_s = 0.0;
};

/// Per history node: the largest radial offset from the bore axis.
struct NodeResult {
  int node = 0;
  std::string label;                 ///< e.g. "rod.node[5]"
  double max_radial_offset_m = 0.0;  ///< max over t of √(y² + z²)
  double final_y_m = 0.0, final_z_m = 0.0;
};

struct RunResults {
  double t_final_s = 0.0;
  long outputs = 0;
  ShotInvariants initial, final;
  /// max |E(t) − E(0)| / |E(0)|: meaningful only for a shot on which nothing does work (free
  /// flight without damping or drives); fired rounds report the energy audit instead.
  double max_energy_error_rel = 0.0;
  double max_angular_momentum_x_error_rel = 0.0;///< max |H_x(t) − H_x(0)| / |H_x(0)|
  double max_linear_momentum_error = 0.0;       ///< max |P(t) − P(0)| [kg m/s]
  double max_quaternion_drift = 0.0;
  double spin_rate_initial_rad_s = 0.0, spin_rate_final_rad_s = 0.0;
  double spin_rate_min_rad_s = 0.0, spin_rate_max_rad_s = 0.0;
  std::vector<NodeResult> nodes;
  /// Launch parameters at shot exit (the base passing the muzzle), interpolated linearly
  /// in time between the two outputs around it; `shot_exited` false if it never did.
  bool shot_exited = false;
  LaunchState at_exit;
  LaunchState last_launch;  ///< at the last output
  double max_bend_m = 0.0;  ///< largest bend over the run (up to exit when it exits)
  std::vector<BandOnsets> band_onsets;  ///< each band's contact onsets in bore (sampled at the outputs)
  EnergyAuditResults energy_audit;      ///< with output.energy_audit (filled by RunCase)
};

class Recorder {
 public:
  Recorder(const ShotModel& model, RecorderOptions options);
  ~Recorder();
  /// Records the state at time t. Throws std::runtime_error if an output file cannot be written.
  void Observe(double t, std::span<const double> y, std::span<const double> yp = {});
  /// True once the run may stop: the shot has left the bore (plus the margin) and the
  /// options ask to stop there.
  [[nodiscard]] bool Done() const { return done_; }
  /// Flushes and closes the history file; writes the ParaView collection.
  void Close();
  [[nodiscard]] const RunResults& Results() const { return results_; }
  /// Column names of the history CSV.
  [[nodiscard]] const std::vector<std::string>& HistoryColumns() const { return columns_; }

 private:
  void WriteSnapshot(double t, std::span<const double> y, size_t index);
  void WriteParaViewFrame(double t, std::span<const double> y, size_t index);
  const ShotModel& model_;
  RecorderOptions options_;
  std::vector<std::string> columns_;
  std::unique_ptr<CsvWriter> history_;
  std::vector<double> row_;
  RunResults results_;
  double spin_angle_unwrapped_ = 0.0, last_raw_angle_ = 0.0;
  size_t next_snapshot_ = 0;
  LaunchParameters launch_;
  ContactOnsetCounter onsets_;
  std::unique_ptr<CsvWriter> launch_csv_;
  bool done_ = false;
  std::vector<PvdEntry> paraview_frames_;
};

}  // namespace shotdyn
