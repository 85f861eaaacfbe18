#pragma once
// The energy balance of a run with the audit on (docs/theory.md §7.1):
//
//   residual = KE + SE − KE0 − SE0 − Σ_k W_k,
//
// KE = Σ ½ m |v|² + ½ ωᵀ I ω over the shot's nodes and the barrel's (if any), SE = ShotModel::PotentialEnergy (elements and penalty
// springs), W_k the integrated works of the loads, constraints and damping
// (models/energy/energy_audit_system.h). The residual is reported relative to the energy
// that went through the books, Σ_k |W_k| (or KE0 + SE0 when that is larger, so a free
// flight with no work has a finite measure): Σ|W_k| bounds |Σ W_k| and does not vanish
// when works cancel (a band spring loaded and unloaded, gravity up then down), and each
// work's integration error scales with its own magnitude.
//
// EnergyAuditLog keeps the balance at every output, writes it as energy.csv and gives the
// values at the shot's exit, the last output and the worst residual.

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lib/io/csv_writer.h"
#include "models/energy/energy_audit_system.h"

namespace shotdyn {

struct EnergyBalance {
  double t_s = 0.0;
  double kinetic_j = 0.0;        ///< the shot's and the barrel's
  double barrel_kinetic_j = 0.0; ///< the barrel's share of kinetic_j
  double strain_j = 0.0;
  std::vector<double> work_j;   ///< per term of EnergyAuditSystem::Terms()
  double total_work_j = 0.0;    ///< Σ W_k over the balance's terms (friction shares excluded)
  double work_scale_j = 0.0;    ///< Σ |W_k| over the same terms
  double residual_j = 0.0;      ///< KE + SE − KE0 − SE0 − Σ W_k
  double residual_rel = 0.0;    ///< |residual| / max(Σ |W_k|, KE0 + SE0)
};

/// The balance at (t, y), y the audit system's full state; `initial` null at t0.
[[nodiscard]] EnergyBalance ComputeEnergyBalance(const EnergyAuditSystem& audit, double t, std::span<const double> y,
                                                 const EnergyBalance* initial);

struct EnergyAuditResults {
  bool enabled = false;
  std::vector<std::string> term_names;
  std::vector<bool> in_balance;
  EnergyBalance initial, final;
  bool has_exit = false;
  EnergyBalance at_exit;          ///< interpolated linearly between the outputs around the exit
  double max_residual_j = 0.0;    ///< max |residual| over all outputs (up to the end)
  /// max_residual_j / max(Σ|W_k| at exit (else at the end), KE0 + SE0): the worst residual
  /// against the total work of the run. (Each output's residual_rel uses the work done so
  /// far; at the first outputs that is a fraction of a joule and the ratio says little.)
  double max_residual_rel = 0.0;
};

class EnergyAuditLog {
 public:
  /// `csv` "" keeps the history in memory only. Throws std::runtime_error if it cannot be written.
  EnergyAuditLog(const EnergyAuditSystem& audit, const std::filesystem::path& csv);
  void Observe(double t, std::span<const double> y);
  /// Closes the file; `t_exit_s` (if the shot left the bore) is where at_exit is taken.
  [[nodiscard]] EnergyAuditResults Finish(std::optional<double> t_exit_s);
  [[nodiscard]] const std::vector<std::string>& Columns() const { return columns_; }

 private:
  const EnergyAuditSystem& audit_;
  std::vector<std::string> columns_;
  std::unique_ptr<CsvWriter> csv_;
  std::vector<EnergyBalance> rows_;
  std::vector<double> row_;
};

}  // namespace shotdyn
