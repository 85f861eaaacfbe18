#include "models/sensitivity/sensitivity_outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace shotdyn {
namespace {

using json = nlohmann::json;

constexpr const char* kQuantityNames[6] = {"y_m", "z_m", "x_m", "vy_m_s", "vz_m_s", "vx_m_s"};
constexpr int kQuantityOffsets[6] = {node_offset::kPosition + 1, node_offset::kPosition + 2, node_offset::kPosition,
                                     node_offset::kVelocity + 1, node_offset::kVelocity + 2, node_offset::kVelocity};

std::vector<double> Scales(const AffineSensitivity& sensitivity) {
  std::vector<double> scales;
  for (int i = 0; i < sensitivity.ParameterCount(); ++i) scales.push_back(sensitivity.ParameterScale(i));
  return scales;
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

/// Launch columns that are not differentiated quantities: the time and the base station
/// (the exit is where base_x = muzzle, so its derivative there is 0 by definition).
bool Skipped(const std::string& column) { return column == "base_x_m"; }

std::string QuantityName(const std::string& column) { return column == "t" ? "t_exit_s" : column; }

}  // namespace

SensitivityOutputs::SensitivityOutputs(const ShotModel& model, const AffineSensitivity& sensitivity,
                                       std::vector<int> history_nodes)
    : model_(model), sensitivity_(sensitivity), nodes_(std::move(history_nodes)),
      fired_(model.GetBore() != nullptr), launch_(model, Scales(sensitivity)) {
  if (fired_) {
    history_ = "t_s";
    for (int i = 0; i < sensitivity_.ParameterCount(); ++i)
      for (const std::string& c : launch_.Columns())
        if (!Skipped(c) && c != "t") history_.append(",d(").append(c).append(")/d(").append(sensitivity_.Parameter(i).key).append(")");
    history_ += "\n";
  }
}

void SensitivityOutputs::Observe(double t, std::span<const double> y, std::span<const double> yp,
                                 std::span<const std::span<const double>> s,
                                 std::span<const std::span<const double>> sp) {
  t_last_ = t;
  if (!fired_) {
    y_last_.assign(y.begin(), y.end());
    s_last_.resize(s.size());
    for (size_t i = 0; i < s.size(); ++i) s_last_[i].assign(s[i].begin(), s[i].end());
    return;
  }
  if (launch_.Exited()) return;
  launch_.Observe(t, y, yp, s, sp);
  std::string row = Number(t);
  const std::vector<std::string>& columns = launch_.Columns();
  for (int i = 0; i < sensitivity_.ParameterCount(); ++i)
    for (size_t c = 0; c < columns.size(); ++c)
      if (!Skipped(columns[c]) && columns[c] != "t") row.append(",").append(Number(launch_.LastDerivatives(i)[c]));
  history_.append(row).append("\n");
}

std::vector<SensitivityOutputs::Row> SensitivityOutputs::Rows() const {
  std::vector<Row> rows;
  const int count = sensitivity_.ParameterCount();
  if (fired_) {
    if (!launch_.Exited()) return rows;
    const std::vector<std::string>& columns = launch_.Columns();
    for (size_t c = 0; c < columns.size(); ++c) {
      if (Skipped(columns[c])) continue;
      Row r{QuantityName(columns[c]), launch_.ExitValues()[c], {}};
      for (int i = 0; i < count; ++i) r.dq_dp.push_back(launch_.ExitDerivatives(i)[c]);
      rows.push_back(std::move(r));
    }
    return rows;
  }
  if (y_last_.empty()) return rows;
  for (const int node : nodes_)
    for (int k = 0; k < 6; ++k) {
      const auto j = static_cast<size_t>(kNodeStateSize * node + kQuantityOffsets[k]);
      Row r{model_.NodeLabel(node) + "." + kQuantityNames[k], y_last_[j], {}};
      for (int i = 0; i < count; ++i) r.dq_dp.push_back(s_last_[static_cast<size_t>(i)][j]);
      rows.push_back(std::move(r));
    }
  return rows;
}

std::string SensitivityOutputs::Finish(const std::function<std::filesystem::path(const std::string&)>& path,
                                       const std::string& solver_json) const {
  const std::vector<Row> rows = Rows();
  json section;
  json parameters = json::array(), derivatives = json::object(), elasticities = json::object(),
       values = json::object(), list = json::array();
  std::string csv = "parameter,quantity,value,dq_dp,elasticity\n";
  for (const Row& r : rows) values[r.quantity] = r.value;
  for (int i = 0; i < sensitivity_.ParameterCount(); ++i) {
    const AffineParameter& p = sensitivity_.Parameter(i);
    parameters.push_back({{"key", p.key}, {"value", p.value}});
    json& d = derivatives[p.key] = json::object();
    json& e = elasticities[p.key] = json::object();
    for (const Row& r : rows) {
      const double dq = r.dq_dp[static_cast<size_t>(i)];
      const double elasticity = r.value != 0.0 ? p.value / r.value * dq : NAN;
      const json ej = std::isfinite(elasticity) ? json(elasticity) : json();
      d[r.quantity] = dq;
      e[r.quantity] = ej;
      csv.append(p.key).append(",").append(r.quantity).append(",").append(Number(r.value)).append(",");
      csv.append(Number(dq)).append(",").append(Number(elasticity)).append("\n");
      list.push_back({{"parameter", p.key}, {"quantity", r.quantity}, {"value", r.value}, {"dq_dp", dq},
                      {"elasticity", ej}});
    }
  }
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(path(name));
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path(name).string());
  };
  write("sensitivity.csv", csv);
  if (fired_) write("sensitivity_history.csv", history_);
  section["parameters"] = parameters;
  section["method"] =
      "IDAS forward sensitivities on ida-klu (corrector: solver.corrector); dF/dp exact (the secant of the affine "
      "residual, or of its exact tangent copy for nu, tilt and clearance: docs/workflows.md); "
      "(dF/dy) s + (dF/dy') s' by " + std::string(JacobianActionMethodName(sensitivity_.Method())) +
      " (docs/solvers.md)";
  section["at"] = fired_ ? (launch_.Exited() ? "shot exit (launch values, exit-time correction included)"
                                             : "none: the shot did not leave the bore")
                         : "the last output (history nodes)";
  section["t_s"] = t_last_;
  section["note"] =
      "local derivatives: where a launch value depends roughly on a parameter (a contact onset moving across "
      "the exit) a finite step gives another answer; compare with a sweep (docs/workflows.md)";
  section["values"] = values;
  section["derivatives"] = derivatives;
  section["elasticities"] = elasticities;
  section["rows"] = list;
  section["solver"] = solver_json.empty() ? json::object() : json::parse(solver_json);
  section["residual_evaluations"] = sensitivity_.ResidualEvaluations();
  section["jacobian_evaluations"] = sensitivity_.JacobianEvaluations();
  return json{{"sensitivity", section}}.dump();
}

}  // namespace shotdyn
