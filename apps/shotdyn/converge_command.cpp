#include "apps/shotdyn/converge_command.h"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/child_runs.h"
#include "apps/shotdyn/default_case.h"
#include "apps/shotdyn/ensemble.h"
#include "apps/shotdyn/progress.h"
#include "apps/shotdyn/run_command.h"
#include "lib/analysis/grid_convergence.h"
#include "lib/io/case_reader.h"
#include "lib/io/csv_writer.h"
#include "lib/io/number_text.h"
#include "lib/io/output_dir.h"
#include "models/output/launch_scale.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMinFactor = 1.2;      // below it successive meshes differ by less than rounding can resolve
constexpr double kToleranceDivisor = 100.0;  // the tolerance run: rtol and every atol / 100

// One `shotdyn run` of the study: a mesh level, or the tolerance run at the finest mesh.
struct Job {
  std::string name;  // level_K or tolerance
  int level = 0;
  int member = 0;  // ensemble member
  bool tolerance = false;
  std::vector<int> elements;  // per refined mesh, in RefinedMesh order
  std::vector<CaseOverride> overrides;
  ChildRunOutcome outcome;
};

// A mesh the study refines: a flexible part of the shot, or the barrel.
struct RefinedMesh {
  std::string name;  // the part's name, or "barrel"
  std::string key;   // its element count's case key, e.g. "part.penetrator.elements"
  std::string what;  // for messages: "part 'penetrator'", "the barrel"
  int elements = 0;  // the count read from the case (level 0)
};

// A launch parameter at exit: a numeric leaf of summary.json's `launch` section.
struct Parameter {
  std::string name;     // e.g. "pitch_rate_rad_s", "bend_by_part_m.sabot"
  std::string pointer;  // JSON pointer into summary.json
};

// The launch parameters of one summary, in a fixed order: every number under
// /launch/at_exit (nested tables flattened with '.'), then /launch/max_bend_in_bore_m.
std::vector<Parameter> LaunchParameters(const json& summary) {
  std::vector<Parameter> out;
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

std::string Quoted(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }
json JsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

bool PlainName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::string CaseText(const std::optional<std::string>& path) {
  if (!path) return std::string(DefaultCaseToml());
  std::ifstream in(*path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

InputError OptionError(const std::string& option, const std::string& message) {
  return InputError("option '" + option + "'", "", 0, message);
}

}  // namespace

int ConvergeCommand(const ConvergeCommandOptions& options) {
  const std::string source = options.case_path ? *options.case_path : std::string("<built-in default>");
  CaseSpec base;
  std::vector<CaseOverride> user;
  std::vector<RefinedMesh> meshes;  // the flexible parts, then the barrel if the case has one
  std::vector<Job> plan;  // one per level, then the tolerance run
  std::vector<Job> jobs;  // what runs: each of plan once per ensemble member
  EnsembleSpec ensemble;
  std::vector<double> base_values;  // of each perturbed key, in the case with the user's overrides
  try {
    if (options.levels < 3)
      throw OptionError("--levels", "a convergence study needs at least 3 meshes, got " + std::to_string(options.levels));
    if (!(options.factor >= kMinFactor) || !std::isfinite(options.factor))
      throw OptionError("--factor", "the refinement factor must be at least " + FormatDouble(kMinFactor) + ", got " +
                                        FormatDouble(options.factor));
    for (const std::string& o : options.overrides) user.push_back(ParseOverride(o));
    if (options.solver) user.push_back({"run.solver", *options.solver});  // checked by the reader like any key
    const auto names = SolverNames();
    auto read = [&](const std::vector<CaseOverride>& overrides) {
      return options.case_path ? ReadCaseFile(*options.case_path, names, overrides)
                               : ReadCaseString(DefaultCaseToml(), source, names, overrides);
    };
    base = read(user);
    if (!base.bore.present)
      throw InputError(source, "bore", 0,
                       "the case has no [bore]: a convergence study compares launch parameters at shot exit, "
                       "which needs a bore for the shot to leave");
    if (base.run.shot_model == RunSpec::ShotModel::kRigid)
      throw InputError(source, "run.shot_model", 0, "a rigid shot has no mesh to refine (expected \"flexible\")");
    for (size_t i = 0; i < base.parts.size(); ++i)
      if (base.parts[i].model == PartSpec::Model::kFlexible)
        meshes.push_back({base.parts[i].name,
                          PlainName(base.parts[i].name) ? "part." + base.parts[i].name + ".elements"
                                                        : "part[" + std::to_string(i) + "].elements",
                          "part '" + base.parts[i].name + "'", base.parts[i].elements});
    if (meshes.empty())
      throw InputError(source, "part.model", 0, "every part is rigid: there is no mesh to refine");
    // The barrel is refined with the shot: the muzzle's motion at exit depends on its mesh.
    if (base.barrel.present) meshes.push_back({"barrel", "barrel.elements", "the barrel", base.barrel.elements});
    // A node given by index is a different station on a refined mesh: refuse it rather than
    // compare different load positions. Node 0 (the rear end) and stations given by `x` are
    // the same on every mesh.
    auto check_ref = [&](const NodeRef& r, const std::string& key) {
      if (r.node && !r.x_m && *r.node != 0)
        throw InputError(source, key + ".node", 0,
                         "node " + std::to_string(*r.node) +
                             " by index is a different station on each refined mesh; give its station with `x` instead");
    };
    for (size_t i = 0; i < base.pins.size(); ++i) check_ref(base.pins[i].at, "pin[" + std::to_string(i) + "]");
    for (size_t i = 0; i < base.drives.size(); ++i) check_ref(base.drives[i].at, "spin_drive[" + std::to_string(i) + "]");
    for (size_t i = 0; i < base.forces.size(); ++i) check_ref(base.forces[i].at, "nodal_force[" + std::to_string(i) + "]");

    // Level k: elements × F^k, rounded; every level strictly finer than the one before.
    for (int k = 0; k < options.levels; ++k) {
      Job job;
      job.name = "level_" + std::to_string(k);
      job.level = k;
      job.overrides = user;
      for (const RefinedMesh& mesh : meshes) {
        const double n = std::round(mesh.elements * std::pow(options.factor, k));
        if (n > 100000) throw InputError(source, mesh.key, 0, job.name + " would need " + FormatDouble(n) +
                                                             " elements (at most 100000): use fewer levels or a smaller factor");
        const int elements = static_cast<int>(n);
        if (k > 0 && elements <= plan.back().elements[job.elements.size()])
          throw OptionError("--factor", "factor " + FormatDouble(options.factor) + " does not refine " +
                                            mesh.what + " (" + std::to_string(mesh.elements) +
                                            " elements) at every level once rounded: use a larger factor");
        job.elements.push_back(elements);
        job.overrides.push_back({mesh.key, std::to_string(elements)});
      }
      plan.push_back(std::move(job));
    }
    Job tol = plan.back();
    tol.name = "tolerance";
    tol.tolerance = true;
    const SolverOptions tight = WithRtol(base.solver, base.solver.rtol / kToleranceDivisor);
    for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
             {"solver.rtol", tight.rtol},
             {"solver.atol_position", tight.atol_position_m},
             {"solver.atol_velocity", tight.atol_velocity_m_s},
             {"solver.atol_orientation", tight.atol_orientation},
             {"solver.atol_angular_velocity", tight.atol_angular_velocity_rad_s}})
      tol.overrides.push_back({key, FormatDouble(value)});
    plan.push_back(std::move(tol));

    // An ensemble: every run of the plan once per member, member m with the same seeded
    // perturbations at every level (common random numbers: the members' sampling noise then
    // cancels from the differences between levels, which the analysis needs).
    ensemble = ParseEnsemble(options.ensemble, options.perturb, options.seed);
    if (!ensemble.perturb.empty())
      base_values = EnsembleBaseValues(ensemble, ApplyOverridesToText(CaseText(options.case_path), source, user), source);
    for (int m = 0; m < ensemble.members; ++m) {
      const std::vector<CaseOverride> member = MemberOverrides(ensemble, base_values, m);
      for (const Job& p : plan) {
        Job job = p;
        job.member = m;
        if (ensemble.members > 1) job.name += MemberSuffix(m);
        job.overrides.insert(job.overrides.end(), member.begin(), member.end());
        jobs.push_back(std::move(job));
      }
    }
    // Every run's case is valid and builds, so no child fails on input once started.
    for (const Job& job : jobs) {
      try {
        const CaseSpec spec = read(job.overrides);
        const ShotModel model(spec);
        if (const std::string why = CreateSolver(spec.run.solver, spec.solver)->Refusal(model); !why.empty())
          throw InputError(source, "run.solver", 0, "solver '" + spec.run.solver + "' cannot take this case: " + why);
      } catch (const std::invalid_argument& e) {
        throw InputError(source, "", 0, job.name + ": " + e.what());
      }
    }
  } catch (const InputError& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  // The whole study is staged and committed at once: the children write inside the staging
  // folder, so an interrupted study leaves no half-written DIR.
  const fs::path final_dir = options.output_dir ? fs::path(*options.output_dir)
                                                : fs::path("out") / ((options.case_path ? fs::path(*options.case_path).stem().string()
                                                                                        : std::string("default")) +
                                                                     "_converge");
  try {
    OutputDirectory out(final_dir);
    const fs::path logs = out.staging_path() / "logs";
    fs::create_directories(logs);
    const int workers_wanted = options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
    const int workers = std::max(1, std::min(workers_wanted, static_cast<int>(jobs.size())));
    // Costliest first (the finest mesh and its tolerance run), so the workers finish together.
    std::vector<size_t> order(jobs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      auto cost = [&](const Job& j) { return 2 * j.level + (j.tolerance ? 1 : 0); };
      return cost(jobs[a]) > cost(jobs[b]);
    });
    std::atomic<size_t> next{0};
    std::mutex progress_mutex;
    int done = 0;
    ProgressLine progress(!options.quiet);
    const double started = progress.Elapsed_s();
    RunningChildren children(options.interrupt);
    auto stop_requested = [&] { return options.interrupt != nullptr && options.interrupt->load(); };
    auto work = [&] {
      for (size_t k; (k = next.fetch_add(1)) < order.size();) {
        Job& job = jobs[order[k]];
        job.outcome = RunCaseChild(children, options.program, options.case_path, job.overrides,
                                   out.staging_path() / job.name, logs / (job.name + ".log"), stop_requested);
        std::lock_guard lock(progress_mutex);
        ++done;
        progress.Show("converge: " + std::to_string(done) + "/" + std::to_string(jobs.size()) + " runs done, " +
                          FormatDuration(progress.Elapsed_s() - started) + " elapsed",
                      static_cast<size_t>(done) == jobs.size());
      }
    };
    {
      const StopRelay relay(children, options.interrupt, options.interrupt_count, [&](bool kill, size_t n) {
        std::lock_guard lock(progress_mutex);
        progress.Clear();
        if (!options.quiet)
          std::fprintf(stderr, kill ? "shotdyn: converge: second stop request: killing %zu running run%s\n"
                                    : "shotdyn: converge: stopping: %zu running run%s asked to stop; nothing is written\n",
                       n, n == 1 ? "" : "s");
      });
      std::vector<std::thread> pool;
      for (int w = 0; w < workers; ++w) pool.emplace_back(work);
      for (auto& t : pool) t.join();
    }
    progress.Clear();
    const double wall_s = progress.Elapsed_s() - started;
    if (stop_requested()) {
      const int signal_number = options.interrupt_signal != nullptr ? options.interrupt_signal() : 0;
      std::fprintf(stderr, "shotdyn: converge: interrupted; nothing written to %s\n", final_dir.string().c_str());
      return kExitSignalBase + (signal_number != 0 ? signal_number : SIGINT);
    }

    // What each run gave. A run that failed, or whose shot never left the bore, has no launch values.
    bool all_ok = true;
    for (Job& job : jobs) {
      if (job.outcome.status == "ok" && !(job.outcome.summary && job.outcome.summary->value(json::json_pointer("/launch/shot_exited"), false))) {
        job.outcome.status = "failed";
        job.outcome.message = "the shot did not leave the bore by run.t_end";
      }
      all_ok = all_ok && job.outcome.status == "ok";
    }
    const std::vector<Parameter> parameters =
        jobs.back().outcome.summary ? LaunchParameters(*jobs.back().outcome.summary) : std::vector<Parameter>{};
    auto value_of = [](const Job& job, const Parameter& p) {
      if (job.outcome.status != "ok" || !job.outcome.summary) return std::numeric_limits<double>::quiet_NaN();
      const json::json_pointer ptr(p.pointer);
      return job.outcome.summary->contains(ptr) ? job.outcome.summary->at(ptr).get<double>()
                                                : std::numeric_limits<double>::quiet_NaN();
    };

    // h: the element size relative to the base mesh, the geometric mean over the refined
    // meshes (flexible parts and barrel) of N_base / N_level (1 at level 0; exactly F^-k when no count is rounded).
    std::vector<double> h;
    for (int k = 0; k < options.levels; ++k) {
      double log_sum = 0;
      for (size_t i = 0; i < meshes.size(); ++i)
        log_sum += std::log(static_cast<double>(plan[0].elements[i]) / plan[static_cast<size_t>(k)].elements[i]);
      h.push_back(std::exp(log_sum / static_cast<double>(meshes.size())));
    }

    // converge.csv: one row per run.
    std::ostringstream csv;
    csv << "run,level,member,status,rtol";
    for (const RefinedMesh& mesh : meshes) csv << "," << CsvField("elements_" + mesh.name);
    csv << ",h";
    for (const Parameter& p : parameters) csv << "," << CsvField(p.name);
    csv << ",steps,wall_time_s,error\n";
    for (const Job& job : jobs) {
      csv << job.name << "," << job.level << "," << job.member << "," << job.outcome.status << ","
          << FormatDouble(job.tolerance ? base.solver.rtol / kToleranceDivisor : base.solver.rtol);
      for (int e : job.elements) csv << "," << e;
      csv << "," << FormatDouble(h[static_cast<size_t>(job.level)]);
      for (const Parameter& p : parameters) csv << "," << Quoted(value_of(job, p));
      const json none;
      const json& s = job.outcome.summary ? *job.outcome.summary : none;
      csv << "," << (s.is_null() ? "" : JsonFieldText(s, RunResultPointer("steps"))) << ","
          << (s.is_null() ? "" : JsonFieldText(s, RunResultPointer("wall_time_s"))) << "," << CsvField(job.outcome.message)
          << "\n";
    }
    WriteTextFileAtomically(out.Path("converge.csv"), csv.str());

    // The analysis, per parameter, on the levels (finest first for the analysis).
    json doc;
    doc["source"] = source;
    doc["complete"] = all_ok;
    doc["levels"] = options.levels;
    doc["factor"] = options.factor;
    doc["h"] = h;
    for (size_t i = 0; i < meshes.size(); ++i) {
      std::vector<int> counts;
      for (int k = 0; k < options.levels; ++k) counts.push_back(plan[static_cast<size_t>(k)].elements[i]);
      doc["elements"][meshes[i].name] = counts;
    }
    doc["overrides"] = json::array();
    for (const CaseOverride& o : user) doc["overrides"].push_back(o.Text());
    doc["rtol"] = base.solver.rtol;
    doc["tolerance_run"] = {{"rtol", base.solver.rtol / kToleranceDivisor},
                            {"atol_divisor", kToleranceDivisor},
                            {"elements_as_level", options.levels - 1}};
    doc["safety_factor"] = GridConvergenceOptions{}.safety_factor;
    if (options.ensemble > 1) {
      doc["ensemble"] = {{"members", options.ensemble}, {"seed", options.seed}, {"perturb", json::array()}};
      for (size_t i = 0; i < ensemble.perturb.size(); ++i)
        doc["ensemble"]["perturb"].push_back({{"key", ensemble.perturb[i].key},
                                              {"relative_amplitude", ensemble.perturb[i].relative},
                                              {"base_value", base_values[i]}});
    }
    // Per level (or the tolerance runs): the ensemble's mean and sample standard deviation
    // (0 for one member); NaN when a member has no value.
    auto stats = [&](int level, bool tolerance, const Parameter& p) {
      std::vector<double> values;
      for (const Job& job : jobs)
        if (job.level == level && job.tolerance == tolerance) values.push_back(value_of(job, p));
      return MemberStats(values);
    };
    std::map<std::string, double> finest;
    for (const Parameter& p : parameters) finest[p.name] = stats(options.levels - 1, false, p).mean;

    struct Row {
      std::string name;
      std::vector<double> values;  // coarse to fine
      double tol_value = 0, order = 0, richardson = 0, gci = 0, scale = 0, spread = 0;  // spread at the finest mesh
      std::string kind;
      bool monotone = false, tol_below = false;
    };
    std::vector<Row> rows;
    json params = json::object();
    for (const Parameter& p : parameters) {
      Row row;
      row.name = p.name;
      std::vector<double> spread;
      for (int k = 0; k < options.levels; ++k) {
        const EnsembleStats st = stats(k, false, p);
        row.values.push_back(st.mean);
        spread.push_back(st.spread);
      }
      row.tol_value = stats(options.levels - 1, true, p).mean;
      row.spread = spread.back();
      const LaunchScale ls = LaunchParameterScale(p.name, finest);
      const double scale = ls.value;
      const std::string basis = ls.basis + " at the finest mesh";
      row.scale = scale;
      json entry = {{"values", json::array()}, {"scale", JsonNumber(scale)}, {"scale_basis", basis}};
      for (double v : row.values) entry["values"].push_back(JsonNumber(v));
      if (options.ensemble > 1) {
        entry["spread"] = json::array();
        entry["standard_error"] = json::array();
        for (double sd : spread) {
          entry["spread"].push_back(JsonNumber(sd));
          entry["standard_error"].push_back(JsonNumber(sd / std::sqrt(options.ensemble)));
        }
      }
      const bool have_all = std::all_of(row.values.begin(), row.values.end(), [](double v) { return std::isfinite(v); });
      if (have_all) {
        const std::vector<double> fine_first(row.values.rbegin(), row.values.rend());
        const std::vector<double> h_fine_first(h.rbegin(), h.rend());
        GridConvergenceOptions go;
        go.scale = scale;  // 0 (a parameter exactly zero on the finest mesh) falls back to |f1|
        // Mesh differences below the time-integration error, measured by the tolerance run,
        // are not discretisation error: such a triple is "converged", given no order.
        const double tol_diff = std::abs(row.tol_value - row.values.back());
        go.noise = std::max(std::isfinite(tol_diff) ? tol_diff : 0.0, kLaunchNoiseFraction * scale);
        const auto triples = AnalyseGridConvergence(fine_first, h_fine_first, go);
        const TripleConvergence& t = triples.front();  // the finest three meshes
        row.kind = ToString(t.kind);
        row.order = t.order;
        row.richardson = t.richardson;
        row.gci = t.gci_fine;
        row.monotone = std::all_of(triples.begin(), triples.end(), [](const TripleConvergence& x) {
          return x.kind == ConvergenceKind::kMonotone || x.kind == ConvergenceKind::kConverged;
        });
        entry["kind"] = row.kind;
        entry["monotone"] = row.monotone;
        entry["order"] = JsonNumber(t.order);
        entry["richardson"] = JsonNumber(t.richardson);
        entry["gci_fine"] = JsonNumber(t.gci_fine);
        entry["triples"] = json::array();
        for (const TripleConvergence& x : triples)
          entry["triples"].push_back({{"finest_level", options.levels - 1 - static_cast<int>(x.finest)},
                                      {"kind", ToString(x.kind)},
                                      {"order", JsonNumber(x.order)},
                                      {"richardson", JsonNumber(x.richardson)},
                                      {"gci_fine", JsonNumber(x.gci_fine)},
                                      {"r21", x.r21},
                                      {"r32", x.r32}});
        // The discretisation error of the finest mesh: |f1 − f_ext| when the order is known,
        // else the finest pair's difference (the most that is known of it).
        const double disc = t.kind == ConvergenceKind::kMonotone ? std::abs(t.e21 / std::expm1(t.order * std::log(t.r21)))
                                                                 : std::abs(t.e21);
        row.tol_below = std::isfinite(tol_diff) && tol_diff < disc;
        entry["discretisation_error"] = JsonNumber(disc);
        entry["discretisation_error_basis"] =
            t.kind == ConvergenceKind::kMonotone ? "|f_finest - f_richardson|" : "|f_finest - f_next_coarser|";
        entry["tolerance_value"] = JsonNumber(row.tol_value);
        entry["tolerance_difference"] = JsonNumber(tol_diff);
        entry["tolerance_below_discretisation"] = row.tol_below;
      } else {
        row.kind = "missing";
        entry["kind"] = "missing";
        entry["monotone"] = false;
      }
      params[p.name] = entry;
      rows.push_back(std::move(row));
    }
    doc["parameters"] = params;
    doc["runs"] = json::array();
    for (const Job& job : jobs)
      doc["runs"].push_back({{"name", job.name}, {"status", job.outcome.status}, {"message", job.outcome.message}});
    doc["wall_time_s"] = wall_s;
    WriteTextFileAtomically(out.Path("summary.json"), doc.dump(2) + "\n");
    out.Commit();

    // The report.
    std::printf("shotdyn: converge '%s': %d levels, factor %s, %s (%zu runs, %.3g s wall, %d worker%s)\n", source.c_str(),
                options.levels, FormatDouble(options.factor).c_str(), all_ok ? "all runs complete" : "SOME RUNS FAILED",
                jobs.size(), wall_s, workers, workers == 1 ? "" : "s");
    std::printf("  %-28s", "elements");
    for (int k = 0; k < options.levels; ++k) {
      std::string e;
      for (int n : plan[static_cast<size_t>(k)].elements) e += (e.empty() ? "" : "+") + std::to_string(n);
      std::printf(" %12s", e.c_str());
    }
    std::printf(" %12s\n", "rtol/100");
    if (options.ensemble > 1)
      std::printf("  (means over %d members; the spread is their standard deviation at the finest mesh)\n",
                  options.ensemble);
    for (const Row& r : rows) {
      std::printf("  %-28s", r.name.c_str());
      for (double v : r.values) std::printf(" %12.6g", v);
      std::printf(" %12.6g  ", r.tol_value);
      if (r.kind == "monotone")
        std::printf("p = %5.2f, Richardson %-12.6g GCI %6.3g %% of %.3g%s\n", r.order, r.richardson, 100 * r.gci, r.scale,
                    r.tol_below ? "" : "; tolerance error NOT below discretisation error");
      else
        std::printf("%s%s\n", r.kind.c_str(), r.kind == "converged" ? "" : ": no order");
      if (options.ensemble > 1) std::printf("  %-28s spread %.3g (%.3g %% of the scale)\n", "", r.spread, 100 * r.spread / r.scale);
    }
    std::printf("shotdyn: results in %s (converge.csv, summary.json, level_K/, tolerance/, logs/)\n",
                final_dir.string().c_str());
    for (const Job& job : jobs)
      if (job.outcome.status != "ok")
        std::fprintf(stderr, "shotdyn: converge: %s %s: %s\n", job.name.c_str(), job.outcome.status.c_str(),
                     job.outcome.message.c_str());
    return all_ok ? kExitOk : kExitSolverFailure;
  } catch (const std::exception& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace shotdyn
