#include "models/energy/energy_balance.h"

#include <algorithm>
#include <cmath>

#include "models/shot/diagnostics.h"

namespace shotdyn {

namespace {

void CloseBalance(const EnergyAuditSystem& audit, EnergyBalance& b, const EnergyBalance& initial) {
  b.total_work_j = b.work_scale_j = 0.0;
  for (size_t i = 0; i < b.work_j.size(); ++i)
    if (audit.InBalance(i)) {
      b.total_work_j += b.work_j[i];
      b.work_scale_j += std::abs(b.work_j[i]);
    }
  b.residual_j = b.kinetic_j + b.strain_j - initial.kinetic_j - initial.strain_j - b.total_work_j;
  const double scale = std::max(b.work_scale_j, std::abs(initial.kinetic_j + initial.strain_j));
  b.residual_rel = scale > 0.0 ? std::abs(b.residual_j) / scale : 0.0;
}

}  // namespace

EnergyBalance ComputeEnergyBalance(const EnergyAuditSystem& audit, double t, std::span<const double> y,
                                   const EnergyBalance* initial) {
  const ShotModel& model = audit.Model();
  const auto n = static_cast<size_t>(model.Size());
  EnergyBalance b;
  b.t_s = t;
  for (int node = model.BarrelFirstNode(); node < model.Mesh().StateNodeCount(); ++node) {
    const MeshNode& m = model.Node(node);
    const Vec3<double> v = NodeVelocity(y, node);
    const Vec3<double> w(y[static_cast<size_t>(kNodeStateSize * node + node_offset::kAngularVelocity)],
                         y[static_cast<size_t>(kNodeStateSize * node + node_offset::kAngularVelocity + 1)],
                         y[static_cast<size_t>(kNodeStateSize * node + node_offset::kAngularVelocity + 2)]);
    b.barrel_kinetic_j += 0.5 * m.mass_kg * v.squaredNorm() + 0.5 * w.dot(m.inertia_L_kg_m2.cwiseProduct(w));
  }
  b.kinetic_j = ComputeInvariants(model, y.first(n)).kinetic_energy_j + b.barrel_kinetic_j;
  b.strain_j = model.PotentialEnergy(y.first(n));
  b.work_j.assign(y.begin() + static_cast<std::ptrdiff_t>(n), y.end());
  CloseBalance(audit, b, initial != nullptr ? *initial : b);
  return b;
}

namespace {

/// (1 − f) a + f b, entry by entry, with the residual recomputed from the interpolated terms.
EnergyBalance InterpolateBalance(const EnergyAuditSystem& audit, const EnergyBalance& a, const EnergyBalance& b,
                                 double f, const EnergyBalance& initial) {
  auto mix = [f](double u, double v) { return (1.0 - f) * u + f * v; };
  EnergyBalance r;
  r.t_s = mix(a.t_s, b.t_s);
  r.kinetic_j = mix(a.kinetic_j, b.kinetic_j);
  r.barrel_kinetic_j = mix(a.barrel_kinetic_j, b.barrel_kinetic_j);
  r.strain_j = mix(a.strain_j, b.strain_j);
  for (size_t i = 0; i < a.work_j.size(); ++i) r.work_j.push_back(mix(a.work_j[i], b.work_j[i]));
  CloseBalance(audit, r, initial);
  return r;
}

}  // namespace

EnergyAuditLog::EnergyAuditLog(const EnergyAuditSystem& audit, const std::filesystem::path& csv) : audit_(audit) {
  columns_ = {"t", "kinetic_energy_j", "strain_energy_j"};
  for (const auto& term : audit.Terms()) columns_.push_back(term.column);
  for (const char* c : {"total_work_j", "abs_work_j", "residual_j", "residual_rel"}) columns_.push_back(c);
  if (audit.Model().Barrel() != nullptr) columns_.push_back("barrel_kinetic_energy_j");
  if (!csv.empty()) csv_ = std::make_unique<CsvWriter>(csv, columns_);
  row_.resize(columns_.size());
}

void EnergyAuditLog::Observe(double t, std::span<const double> y) {
  rows_.push_back(ComputeEnergyBalance(audit_, t, y, rows_.empty() ? nullptr : &rows_.front()));
  if (!csv_) return;
  const EnergyBalance& b = rows_.back();
  size_t c = 0;
  for (double v : {b.t_s, b.kinetic_j, b.strain_j}) row_[c++] = v;
  for (double w : b.work_j) row_[c++] = w;
  for (double v : {b.total_work_j, b.work_scale_j, b.residual_j, b.residual_rel}) row_[c++] = v;
  if (c < row_.size()) row_[c++] = b.barrel_kinetic_j;
  csv_->WriteRow(row_);
}

EnergyAuditResults EnergyAuditLog::Finish(std::optional<double> t_exit_s) {
  if (csv_) csv_->Close();
  EnergyAuditResults r;
  r.enabled = true;
  for (size_t i = 0; i < audit_.Terms().size(); ++i) {
    r.term_names.push_back(audit_.Terms()[i].name);
    r.in_balance.push_back(audit_.InBalance(i));
  }
  if (rows_.empty()) return r;
  r.initial = rows_.front();
  r.final = rows_.back();
  for (const auto& b : rows_) r.max_residual_j = std::max(r.max_residual_j, std::abs(b.residual_j));
  if (t_exit_s) {
    const auto after = std::find_if(rows_.begin(), rows_.end(), [&](const EnergyBalance& b) { return b.t_s >= *t_exit_s; });
    if (after != rows_.end()) {
      const EnergyBalance& b = *after;
      const EnergyBalance& a = after == rows_.begin() ? b : *(after - 1);
      const double f = b.t_s > a.t_s ? std::clamp((*t_exit_s - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 1.0;
      r.at_exit = InterpolateBalance(audit_, a, b, f, r.initial);
      r.has_exit = true;
    }
  }
  // Relative to the whole run's work (at exit, else at the end): early outputs, where little
  // work has been done yet, would otherwise dominate with a residual of micro-joules.
  const EnergyBalance& whole = r.has_exit ? r.at_exit : r.final;
  const double scale = std::max(whole.work_scale_j, std::abs(r.initial.kinetic_j + r.initial.strain_j));
  r.max_residual_rel = scale > 0.0 ? r.max_residual_j / scale : 0.0;
  return r;
}

}  // namespace shotdyn
