#include "apps/shotdyn/converge_outputs.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "apps/shotdyn/child_runs.h"
#include "lib/io/csv_writer.h"
#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

using nlohmann::json;

std::string Quoted(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }
json JsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// summary.json's entry of one parameter.
json ParameterEntry(const ConvergeCommandOptions& options, const ParameterVerdict& row) {
  json entry = {{"values", json::array()}, {"scale", JsonNumber(row.scale)}, {"scale_basis", row.scale_basis}};
  for (double v : row.values) entry["values"].push_back(JsonNumber(v));
  if (options.ensemble > 1) {
    entry["spread"] = json::array();
    entry["standard_error"] = json::array();
    for (double sd : row.spread) {
      entry["spread"].push_back(JsonNumber(sd));
      entry["standard_error"].push_back(JsonNumber(sd / std::sqrt(options.ensemble)));
    }
  }
  if (row.kind == "missing") {
    entry["kind"] = "missing";
    entry["monotone"] = false;
    return entry;
  }
  const TripleConvergence& t = row.triples.front();  // the finest three meshes
  entry["kind"] = row.kind;
  entry["monotone"] = row.monotone;
  entry["order"] = JsonNumber(t.order);
  entry["richardson"] = JsonNumber(t.richardson);
  entry["gci_fine"] = JsonNumber(t.gci_fine);
  entry["triples"] = json::array();
  for (const TripleConvergence& x : row.triples)
    entry["triples"].push_back({{"finest_level", options.levels - 1 - static_cast<int>(x.finest)},
                                {"kind", ToString(x.kind)},
                                {"order", JsonNumber(x.order)},
                                {"richardson", JsonNumber(x.richardson)},
                                {"gci_fine", JsonNumber(x.gci_fine)},
                                {"r21", x.r21},
                                {"r32", x.r32}});
  entry["discretisation_error"] = JsonNumber(row.disc);
  entry["discretisation_error_basis"] =
      t.kind == ConvergenceKind::kMonotone ? "|f_finest - f_richardson|" : "|f_finest - f_next_coarser|";
  entry["tolerance_value"] = JsonNumber(row.tol_value);
  entry["tolerance_difference"] = JsonNumber(row.tol_diff);
  entry["tolerance_below_discretisation"] = row.tol_below;
  return entry;
}

}  // namespace

std::string ConvergeCsv(const ConvergePlan& plan, const ConvergeAnalysis& analysis) {
  std::ostringstream csv;
  csv << "run,level,member,status,rtol";
  for (const RefinedMesh& mesh : plan.meshes) csv << "," << CsvField("elements_" + mesh.name);
  csv << ",h";
  for (const LaunchParameter& p : analysis.parameters) csv << "," << CsvField(p.name);
  csv << ",steps,wall_time_s,error\n";
  for (const ConvergeJob& job : plan.jobs) {
    csv << job.name << "," << job.level << "," << job.member << "," << job.outcome.status << ","
        << FormatDouble(job.tolerance ? plan.base.solver.rtol / kConvergeToleranceDivisor : plan.base.solver.rtol);
    for (int e : job.elements) csv << "," << e;
    csv << "," << FormatDouble(analysis.h[static_cast<size_t>(job.level)]);
    for (const LaunchParameter& p : analysis.parameters) csv << "," << Quoted(LaunchValue(job, p));
    const json none;
    const json& s = job.outcome.summary ? *job.outcome.summary : none;
    csv << "," << (s.is_null() ? "" : JsonFieldText(s, RunResultPointer("steps"))) << ","
        << (s.is_null() ? "" : JsonFieldText(s, RunResultPointer("wall_time_s"))) << "," << CsvField(job.outcome.message)
        << "\n";
  }
  return csv.str();
}

json ConvergeSummary(const ConvergeCommandOptions& options, const ConvergePlan& plan, const ConvergeAnalysis& analysis,
                     const ConvergeRunsDone& done) {
  json doc;
  doc["source"] = plan.source;
  doc["complete"] = done.all_ok;
  doc["levels"] = options.levels;
  doc["factor"] = options.factor;
  doc["h"] = analysis.h;
  for (size_t i = 0; i < plan.meshes.size(); ++i) {
    std::vector<int> counts;
    for (int k = 0; k < options.levels; ++k) counts.push_back(plan.level_runs[static_cast<size_t>(k)].elements[i]);
    doc["elements"][plan.meshes[i].name] = counts;
  }
  doc["overrides"] = json::array();
  for (const CaseOverride& o : plan.user) doc["overrides"].push_back(o.Text());
  doc["rtol"] = plan.base.solver.rtol;
  doc["tolerance_run"] = {{"rtol", plan.base.solver.rtol / kConvergeToleranceDivisor},
                          {"atol_divisor", kConvergeToleranceDivisor},
                          {"elements_as_level", options.levels - 1}};
  doc["safety_factor"] = GridConvergenceOptions{}.safety_factor;
  if (options.ensemble > 1) {
    doc["ensemble"] = {{"members", options.ensemble}, {"seed", options.seed}, {"perturb", json::array()}};
    for (size_t i = 0; i < plan.ensemble.perturb.size(); ++i)
      doc["ensemble"]["perturb"].push_back({{"key", plan.ensemble.perturb[i].key},
                                            {"relative_amplitude", plan.ensemble.perturb[i].relative},
                                            {"base_value", plan.base_values[i]}});
  }
  json params = json::object();
  for (const ParameterVerdict& row : analysis.verdicts) params[row.name] = ParameterEntry(options, row);
  doc["parameters"] = params;
  doc["runs"] = json::array();
  for (const ConvergeJob& job : plan.jobs)
    doc["runs"].push_back({{"name", job.name}, {"status", job.outcome.status}, {"message", job.outcome.message}});
  doc["wall_time_s"] = done.wall_s;
  return doc;
}

void PrintConvergeReport(const ConvergeCommandOptions& options, const ConvergePlan& plan,
                         const ConvergeAnalysis& analysis, const ConvergeRunsDone& done,
                         const std::filesystem::path& final_dir) {
  std::printf("shotdyn: converge '%s': %d levels, factor %s, %s (%zu runs, %.3g s wall, %d worker%s)\n",
              plan.source.c_str(), options.levels, FormatDouble(options.factor).c_str(),
              done.all_ok ? "all runs complete" : "SOME RUNS FAILED", plan.jobs.size(), done.wall_s, done.workers,
              done.workers == 1 ? "" : "s");
  std::printf("  %-28s", "elements");
  for (int k = 0; k < options.levels; ++k) {
    std::string e;
    for (int n : plan.level_runs[static_cast<size_t>(k)].elements) {
      if (!e.empty()) e += '+';  // (not `(cond ? "" : "+") + …`: GCC 12 warns a false -Wrestrict on it here)
      e += std::to_string(n);
    }
    std::printf(" %12s", e.c_str());
  }
  std::printf(" %12s\n", "rtol/100");
  if (options.ensemble > 1)
    std::printf("  (means over %d members; the spread is their standard deviation at the finest mesh)\n",
                options.ensemble);
  for (const ParameterVerdict& r : analysis.verdicts) {
    std::printf("  %-28s", r.name.c_str());
    for (double v : r.values) std::printf(" %12.6g", v);
    std::printf(" %12.6g  ", r.tol_value);
    if (r.kind == "monotone")
      std::printf("p = %5.2f, Richardson %-12.6g GCI %6.3g %% of %.3g%s\n", r.order, r.richardson, 100 * r.gci, r.scale,
                  r.tol_below ? "" : "; tolerance error NOT below discretisation error");
    else
      std::printf("%s%s\n", r.kind.c_str(), r.kind == "converged" ? "" : ": no order");
    if (options.ensemble > 1)
      std::printf("  %-28s spread %.3g (%.3g %% of the scale)\n", "", r.spread.back(), 100 * r.spread.back() / r.scale);
  }
  std::printf("shotdyn: results in %s (converge.csv, summary.json, level_K/, tolerance/, logs/)\n",
              final_dir.string().c_str());
  for (const ConvergeJob& job : plan.jobs)
    if (job.outcome.status != "ok")
      std::fprintf(stderr, "shotdyn: converge: %s %s: %s\n", job.name.c_str(), job.outcome.status.c_str(),
                   job.outcome.message.c_str());
}

}  // namespace shotdyn
