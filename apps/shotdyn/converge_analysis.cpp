#include "apps/shotdyn/converge_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "apps/shotdyn/ensemble.h"
#include "models/output/launch_scale.h"

namespace shotdyn {
namespace {

using nlohmann::json;

std::vector<double> RelativeElementSizes(const ConvergeCommandOptions& options, const ConvergePlan& plan) {
  std::vector<double> h;
  for (int k = 0; k < options.levels; ++k) {
    double log_sum = 0;
    for (size_t i = 0; i < plan.meshes.size(); ++i)
      log_sum += std::log(static_cast<double>(plan.level_runs[0].elements[i]) / plan.level_runs[static_cast<size_t>(k)].elements[i]);
    h.push_back(std::exp(log_sum / static_cast<double>(plan.meshes.size())));
  }
  return h;
}

// Per level (or the tolerance runs): the ensemble's mean and sample standard deviation
// (0 for one member); NaN when a member has no value.
EnsembleStats LevelStats(const ConvergePlan& plan, int level, bool tolerance, const LaunchParameter& p) {
  std::vector<double> values;
  for (const ConvergeJob& job : plan.jobs)
    if (job.level == level && job.tolerance == tolerance) values.push_back(LaunchValue(job, p));
  return MemberStats(values);
}

// The analysis, per parameter, on the levels (finest first for the analysis).
ParameterVerdict Verdict(const ConvergeCommandOptions& options, const ConvergePlan& plan, const std::vector<double>& h,
                         const std::map<std::string, double>& finest, const LaunchParameter& p) {
  ParameterVerdict row;
  row.name = p.name;
  for (int k = 0; k < options.levels; ++k) {
    const EnsembleStats st = LevelStats(plan, k, false, p);
    row.values.push_back(st.mean);
    row.spread.push_back(st.spread);
  }
  row.tol_value = LevelStats(plan, options.levels - 1, true, p).mean;
  const LaunchScale ls = LaunchParameterScale(p.name, finest);
  row.scale = ls.value;
  row.scale_basis = ls.basis + " at the finest mesh";
  const bool have_all = std::all_of(row.values.begin(), row.values.end(), [](double v) { return std::isfinite(v); });
  if (!have_all) {
    row.kind = "missing";
    return row;
  }
  const std::vector<double> fine_first(row.values.rbegin(), row.values.rend());
  const std::vector<double> h_fine_first(h.rbegin(), h.rend());
  GridConvergenceOptions go;
  go.scale = row.scale;  // 0 (a parameter exactly zero on the finest mesh) falls back to |f1|
  // Mesh differences below the time-integration error, measured by the tolerance run,
  // are not discretisation error: such a triple is "converged", given no order.
  row.tol_diff = std::abs(row.tol_value - row.values.back());
  go.noise = std::max(std::isfinite(row.tol_diff) ? row.tol_diff : 0.0, kLaunchNoiseFraction * row.scale);
  row.triples = AnalyseGridConvergence(fine_first, h_fine_first, go);
  const TripleConvergence& t = row.triples.front();  // the finest three meshes
  row.kind = ToString(t.kind);
  row.order = t.order;
  row.richardson = t.richardson;
  row.gci = t.gci_fine;
  row.monotone = std::all_of(row.triples.begin(), row.triples.end(), [](const TripleConvergence& x) {
    return x.kind == ConvergenceKind::kMonotone || x.kind == ConvergenceKind::kConverged;
  });
  // The discretisation error of the finest mesh: |f1 − f_ext| when the order is known,
  // else the finest pair's difference (the most that is known of it).
  row.disc = t.kind == ConvergenceKind::kMonotone ? std::abs(t.e21 / std::expm1(t.order * std::log(t.r21)))
                                                  : std::abs(t.e21);
  row.tol_below = std::isfinite(row.tol_diff) && row.tol_diff < row.disc;
  return row;
}

}  // namespace

std::vector<LaunchParameter> LaunchParameters(const json& summary) {
  std::vector<LaunchParameter> out;
  const json::json_pointer at_exit("/launch/at_exit");
  if (!summary.contains(at_exit)) return out;
  for (const auto& [key, value] : summary.at(at_exit).items()) {
    if (value.is_number()) out.push_back({key, "/launch/at_exit/" + key});
    if (value.is_object())
      for (const auto& [sub, v] : value.items())
        if (v.is_number()) out.push_back({key + "." + sub, "/launch/at_exit/" + key + "/" + sub});
  }
  if (summary.contains(json::json_pointer("/launch/max_bend_in_bore_m")))
    out.push_back({"max_bend_in_bore_m", "/launch/max_bend_in_bore_m"});
  return out;
}

double LaunchValue(const ConvergeJob& job, const LaunchParameter& p) {
  if (job.outcome.status != "ok" || !job.outcome.summary) return std::numeric_limits<double>::quiet_NaN();
  const json::json_pointer ptr(p.pointer);
  return job.outcome.summary->contains(ptr) ? job.outcome.summary->at(ptr).get<double>()
                                            : std::numeric_limits<double>::quiet_NaN();
}

ConvergeAnalysis AnalyseConvergeStudy(const ConvergeCommandOptions& options, const ConvergePlan& plan) {
  ConvergeAnalysis a;
  a.parameters = plan.jobs.back().outcome.summary ? LaunchParameters(*plan.jobs.back().outcome.summary)
                                                  : std::vector<LaunchParameter>{};
  a.h = RelativeElementSizes(options, plan);
  std::map<std::string, double> finest;
  for (const LaunchParameter& p : a.parameters) finest[p.name] = LevelStats(plan, options.levels - 1, false, p).mean;
  for (const LaunchParameter& p : a.parameters) a.verdicts.push_back(Verdict(options, plan, a.h, finest, p));
  return a;
}

}  // namespace shotdyn
