// Stiff-barrel limit check. See stiff_barrel.toml and stiff_barrel_supports.toml for what it shows.
//
// Two configurations of the tank gun's barrel, each scored against the rigid-bore run:
//   - stiff_barrel.toml: the tank gun's two cradle bearings, barrel E × 1e6 (E × 1000 is not
//     stiff enough on two bearings: the 3.7 m overhang), bearings × 1e6;
//   - stiff_barrel_supports.toml: the E × 1000 on stiff distributed supports, 17
//     bearings one every 0.33 m (each × 1e6, as the first file's).
// Each level fires the round twice at the same shot mesh and tolerance: coupled (the case as
// written, recoil locked) and rigid (the same spec with the [barrel] removed: the bands on the
// rigid straight bore of the same radius). The two files' shots are the same (the check shows
// their rigid-bore models give the same residual at the rigid run's states), so one rigid run
// per mesh and tolerance serves both. Quick (ctest): the shot at half the case's mesh
// (40 + 12), rtol 1e-8, both configurations. Full: 2N = 160 + 48 and 4N = 320 + 96 (N = 80 +
// 24, the case's), each at rtol 1e-8 and 1e-9 (every atol with it), both configurations, all
// scored; reported, not scored: the two-bearing coupled run at N, 1e-8 with the barrel's
// stiffnesses × 1e-3 … × 10 (E × 1e3 … 1e7), and with E × 1e3 under gravity in both runs (the
// barrel's droop); the 17-bearing run with its bearings × 1e-3 … × 1 (5e11 … 5e14 N/m) at
// N, 1e-8, and with bearings × 1e-3 (E's factor, 5e11 N/m) at 2N, 1e-9.
//
// Besides the launch parameters, the check compares the two models' force on the shot at the
// same shot state: at output times of the rigid run, the coupled model's residual with the
// shot's states and rates of the rigid run and the barrel at its start (at rest; straight, as
// the case has no gravity) against the rigid model's. The difference is the band contact against the barrel element
// versus against the rigid bore, the barrel's droop and nothing else (every other load on the
// shot is the same code); it is printed and written to force_difference.csv, so a launch
// difference can be told apart from a contact that differs.
//
// Writes levels.csv (one row per run: level, coupled flag, configuration, shot elements, rtol,
// the barrel's E factor, bearing stiffness, the launch parameters at exit, steps, CPU s),
// compare.csv (one row per level and parameter: rigid, coupled, difference, limit),
// force_difference.csv, and the launch histories of the finest level's runs (launch_rigid.csv,
// launch_coupled.csv; launch_coupled_supports.csv, the 17-bearing run) for the plot.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "models/output/launch_scale.h"
#include "models/output/recorder.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

// The launch parameters the issue names (exit time and velocity, pitch and yaw rates, bounce
// velocities, pitch and yaw), plus the bounces, reported but not scored (not named).
const std::vector<std::string> kScored = {"t_s",           "axial_velocity_m_s",    "pitch_rate_rad_s",
                                          "yaw_rate_rad_s", "bounce_velocity_y_m_s", "bounce_velocity_z_m_s",
                                          "pitch_rad",      "yaw_rad"};
const std::vector<std::string> kReported = {"bounce_y_m", "bounce_z_m"};

// Gun steel's Young's modulus, the tank gun's barrel (cases/tank_gun_120mm.toml): the case
// files' E over it is the factor they stiffen the barrel by.
constexpr double kGunSteelE_pa = 207.0e9;

// The two barrel configurations, in the order of their case files.
enum Config : int { kTwoBearings = 0, kDistributed = 1 };

struct Level {
  int config = kTwoBearings;                     // which case file's barrel
  int mesh_factor_num = 1, mesh_factor_den = 1;  // shot elements × num / den
  double rtol_divisor = 1;                       // rtol and every atol / this
  double stiffness_factor = 1;                   // barrel E, bearing and recoil stiffness × this (coupled run)
  double bearing_factor = 1;                     // the bearings' stiffness alone × this, on top (coupled run)
  bool scored = true;                            // the 1 % comparison applies (the stiffness sweeps are reported only)
  bool gravity = false;                          // both runs under 9.81 m/s² in -y (the barrel drooped)
};

struct Fired {
  bool ok = false;
  std::map<std::string, double> at_exit;
  long steps = 0;
  double cpu_s = 0;
  // Rigid run only: (t, y, y') at a few output times for the force comparison.
  std::vector<double> sample_t;
  std::vector<std::vector<double>> sample_y, sample_yp;
};

CaseSpec AtLevel(CaseSpec c, const Level& level, bool coupled) {
  for (PartSpec& p : c.parts) p.elements = std::max(1, p.elements * level.mesh_factor_num / level.mesh_factor_den);
  if (level.rtol_divisor != 1) c.solver = WithRtol(c.solver, c.solver.rtol / level.rtol_divisor);
  if (level.gravity) c.gravity = GravitySpec{0.0, -9.81, 0.0};
  if (!coupled) {
    c.barrel = BarrelSpec{};  // bore.radius (set from the barrel's inner diameter) stays
    return c;
  }
  MaterialSpec& m = c.barrel.material;
  m.youngs_modulus_pa *= level.stiffness_factor;
  m.shear_modulus_pa *= level.stiffness_factor;  // G from E and ν when the file gives ν
  for (BarrelBearingSpec& b : c.barrel.bearings) b.stiffness *= level.stiffness_factor * level.bearing_factor;
  c.barrel.recoil.stiffness_n_m *= level.stiffness_factor;
  return c;
}

std::string LevelName(const Level& level, const CaseSpec& coupled) {
  std::string s = level.mesh_factor_den > 1 ? "N/" + std::to_string(level.mesh_factor_den)
                                            : (level.mesh_factor_num > 1 ? std::to_string(level.mesh_factor_num) + "N" : std::string("N"));
  if (level.rtol_divisor != 1) s += ", rtol/" + std::to_string(static_cast<int>(level.rtol_divisor));
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %zu brg %.0e, E x %g", coupled.barrel.bearings.size(),
                coupled.barrel.bearings.empty() ? 0.0 : coupled.barrel.bearings.front().stiffness,
                coupled.barrel.material.youngs_modulus_pa / kGunSteelE_pa);
  s += buf;
  if (level.gravity) s += ", gravity";
  return s;
}

/// The largest |r_a − r_b| of two models' residuals at the same (t, y, y′): both files' rigid
/// models at the rigid run's samples, to show the two files fire the same shot.
double ResidualDifference(const CaseSpec& a_spec, const CaseSpec& b_spec, const std::vector<double>& t,
                          const std::vector<std::vector<double>>& y, const std::vector<std::vector<double>>& yp) {
  const ShotModel a(a_spec), b(b_spec);
  if (a.Size() != b.Size()) return INFINITY;
  std::vector<double> ra(static_cast<size_t>(a.Size())), rb(ra.size());
  double worst = 0;
  for (size_t s = 0; s < t.size(); ++s) {
    (void)a.Residual(t[s], y[s], yp[s], ra);
    (void)b.Residual(t[s], y[s], yp[s], rb);
    for (size_t i = 0; i < ra.size(); ++i) worst = std::max(worst, std::abs(ra[i] - rb[i]));
  }
  return worst;
}

bool SameRunSettings(const CaseSpec& a, const CaseSpec& b) {
  const SolverOptions &p = a.solver, &q = b.solver;
  return a.run.solver == b.run.solver && a.run.t_end_s == b.run.t_end_s && a.output.interval_s == b.output.interval_s &&
         p.rtol == q.rtol && p.atol_position_m == q.atol_position_m && p.atol_velocity_m_s == q.atol_velocity_m_s &&
         p.atol_orientation == q.atol_orientation && p.atol_angular_velocity_rad_s == q.atol_angular_velocity_rad_s &&
         p.max_order == q.max_order && p.max_step_s == q.max_step_s && p.initial_step_s == q.initial_step_s;
}

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void Fire(const CaseSpec& c, Fired& out, const std::string& launch_csv, bool keep_samples) {
  const ShotModel model(c);
  RecorderOptions ro;
  ro.stop_at_shot_exit = true;
  ro.launch_csv = launch_csv;
  Recorder recorder(model, ro);
  const auto n = static_cast<size_t>(model.Size());
  std::vector<double> times;
  const double dt = c.output.interval_s;
  for (long i = 1; static_cast<double>(i) * dt <= c.run.t_end_s * (1 + 1e-12); ++i) times.push_back(static_cast<double>(i) * dt);
  auto solver = CreateSolver(c.run.solver, c.solver);
  long k = 0;
  const double cpu0 = CpuSeconds();
  const SolverSummary s = shotdyn::Simulate(model, *solver, times, [&](double t, std::span<const double> y, std::span<const double> yp) {
    recorder.Observe(t, y.first(n), yp.first(n));
    if (keep_samples && (k++ % 25) == 12) {  // every 0.5 ms at the 20 µs output interval
      out.sample_t.push_back(t);
      out.sample_y.emplace_back(y.begin(), y.end());
      out.sample_yp.emplace_back(yp.begin(), yp.end());
    }
    return !recorder.Done();
  });
  out.cpu_s = CpuSeconds() - cpu0;
  out.steps = s.steps;
  const RunResults& r = recorder.Results();
  out.ok = r.shot_exited;
  out.at_exit = LaunchValuesByName(r.at_exit);
}

/// The force comparison at the rigid run's samples: per sample, the net force (y, z) and the
/// largest nodal force and moment difference on the shot, and the net transverse load of the
/// rigid model at that state for scale.
std::vector<std::vector<double>> ForceDifference(const CaseSpec& coupled_spec, const CaseSpec& rigid_spec,
                                                 const Fired& rigid) {
  const ShotModel coupled(coupled_spec), rigid_model(rigid_spec);
  std::vector<std::vector<double>> rows;
  if (rigid_model.MultiplierCount() != 0 || coupled.NodeCount() != rigid_model.NodeCount()) return rows;
  const auto nc = static_cast<size_t>(coupled.Size()), nr = static_cast<size_t>(rigid_model.Size());
  std::vector<double> y0(nc), yp0(nc), yc(nc), ypc(nc), rc(nc), rr(nr), zero(nr, 0.0), rr0(nr);
  coupled.InitialState(0.0, y0, yp0);
  for (size_t s = 0; s < rigid.sample_t.size(); ++s) {
    const double t = rigid.sample_t[s];
    yc = y0;
    std::fill(ypc.begin(), ypc.end(), 0.0);
    std::copy(rigid.sample_y[s].begin(), rigid.sample_y[s].end(), yc.begin());
    std::copy(rigid.sample_yp[s].begin(), rigid.sample_yp[s].end(), ypc.begin());
    (void)coupled.Residual(t, yc, ypc, rc);
    (void)rigid_model.Residual(t, rigid.sample_y[s], rigid.sample_yp[s], rr);
    (void)rigid_model.Residual(t, rigid.sample_y[s], zero, rr0);
    double net_y = 0, net_z = 0, max_f = 0, max_m = 0, load_y = 0, load_z = 0;
    for (int node = 0; node < rigid_model.NodeCount(); ++node) {
      const size_t v = static_cast<size_t>(node) * kNodeStateSize + node_offset::kVelocity;
      const size_t w = static_cast<size_t>(node) * kNodeStateSize + node_offset::kAngularVelocity;
      // Residual rows m v' − f: the difference of the rows is minus the difference of the forces.
      const double dfy = -(rc[v + 1] - rr[v + 1]), dfz = -(rc[v + 2] - rr[v + 2]);
      net_y += dfy;
      net_z += dfz;
      for (int k = 0; k < 3; ++k) {
        max_f = std::max(max_f, std::abs(rc[v + k] - rr[v + k]));
        max_m = std::max(max_m, std::abs(rc[w + k] - rr[w + k]));
      }
      load_y -= rr0[v + 1];
      load_z -= rr0[v + 2];
    }
    rows.push_back({t, net_y, net_z, max_f, max_m, load_y, load_z});
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const std::vector<CaseSpec> configs = {LoadCase(args, "stiff_barrel/stiff_barrel.toml"),
                                         LoadCase(args, "stiff_barrel/stiff_barrel_supports.toml")};
  // Scored levels, each configuration as its file gives it (two bearings with E × 1e6; 17
  // bearings with E × 1e3): quick N/2 at the case's rtol 1e-8; full 2N and 4N (160 + 48,
  // 320 + 96: the default round's converged mesh, docs/firing.md §9; at N = 80 + 24 the launch
  // rates are pre-asymptotic, the yaw rate changes 2.5-fold from N to 2N) at rtol 1e-8 and 1e-9.
  // Full size also fires, reported and plotted, not scored: at N (the sweeps are about
  // stiffness, not mesh), rtol 1e-8, the two-bearing barrel with its E, bearing and recoil
  // stiffness × 1e-3 … × 10 (E × 1e3 … 1e7), and the 17-bearing barrel with its bearings
  // × 1e-3 … × 1 (5e11 … 5e14 N/m; × 1e-3 is E's factor); and at 2N, 1e-9 the 17 bearings
  // × 1e-3 (the scored mesh and tolerance: the bearings as the compliance).
  std::vector<Level> levels;
  for (const int config : {kTwoBearings, kDistributed}) {
    if (args.quick) {
      levels.push_back({.config = config, .mesh_factor_num = 1, .mesh_factor_den = 2});
      continue;
    }
    for (const double rtol_divisor : {1.0, 10.0})
      for (const int mesh : {2, 4}) levels.push_back({.config = config, .mesh_factor_num = mesh, .rtol_divisor = rtol_divisor});
  }
  if (!args.quick) {
    for (double f : {1e-3, 1e-2, 1e-1, 1.0, 10.0}) levels.push_back({.stiffness_factor = f, .scored = false});
    // The E × 1000 on two bearings under gravity in both runs: the barrel's droop on top of its compliance.
    levels.push_back({.stiffness_factor = 1e-3, .scored = false, .gravity = true});
    for (double f : {1e-3, 1e-2, 1e-1, 1.0}) levels.push_back({.config = kDistributed, .bearing_factor = f, .scored = false});
    levels.push_back({.config = kDistributed, .mesh_factor_num = 2, .rtol_divisor = 10, .bearing_factor = 1e-3, .scored = false});
  }
  // A level whose rigid run is another level's (same mesh, tolerance and gravity) shares it:
  // the rigid run does not depend on the configuration (shown below).
  auto rigid_of = [&](size_t i) {
    for (size_t j = 0; j < i; ++j)
      if (levels[j].mesh_factor_num == levels[i].mesh_factor_num && levels[j].mesh_factor_den == levels[i].mesh_factor_den &&
          levels[j].rtol_divisor == levels[i].rtol_divisor && levels[j].gravity == levels[i].gravity)
        return j;
    return i;
  };
  // The finest scored level of each configuration: its launch histories go to the plot.
  std::array<size_t, 2> finest{};
  for (size_t i = 0; i < levels.size(); ++i)
    if (levels[i].scored) finest[static_cast<size_t>(levels[i].config)] = i;
  std::vector<Fired> rigid(levels.size()), coupled(levels.size());
  std::vector<size_t> order(levels.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto cost = [&](size_t i) {  // ~ elements × steps, steps ~ rtol^(-1/2) at BDF order 2
    return levels[i].mesh_factor_num / static_cast<double>(levels[i].mesh_factor_den) * std::sqrt(levels[i].rtol_divisor);
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost(a) > cost(b); });
  std::vector<std::function<void()>> jobs;
  for (const size_t i : order) {  // costliest first
    const auto config = static_cast<size_t>(levels[i].config);
    const std::string coupled_csv = i == finest[config] ? args.out_dir + (levels[i].config == kTwoBearings ? "/launch_coupled.csv" : "/launch_coupled_supports.csv") : "";
    const std::string rigid_csv = i == finest[kTwoBearings] ? args.out_dir + "/launch_rigid.csv" : "";
    // The rigid run's samples (for the force and the two files' comparison) at the first level.
    jobs.push_back([&, i, coupled_csv] { Fire(AtLevel(configs[static_cast<size_t>(levels[i].config)], levels[i], true), coupled[i], coupled_csv, false); });
    if (rigid_of(i) == i)
      jobs.push_back([&, i, rigid_csv] { Fire(AtLevel(configs[kTwoBearings], levels[i], false), rigid[i], rigid_csv, i == 0); });
  }
  RunParallel(std::move(jobs));
  for (size_t i = 0; i < levels.size(); ++i)
    if (rigid_of(i) != i) rigid[i] = rigid[rigid_of(i)];

  Report report("stiff_barrel");
  // The two files fire the same shot: the same run settings and, at the rigid run's states,
  // the same rigid-bore residual (the same code on the same inputs: bit for bit).
  report.CheckTrue("stiff_barrel_supports.toml has stiff_barrel.toml's solver, t_end and output interval",
                   SameRunSettings(configs[kTwoBearings], configs[kDistributed]), "");
  const double same_shot = ResidualDifference(AtLevel(configs[kTwoBearings], levels[0], false),
                                              AtLevel(configs[kDistributed], levels[0], false), rigid[0].sample_t,
                                              rigid[0].sample_y, rigid[0].sample_yp);
  report.CheckTrue("both files' rigid-bore models give the same residual at the rigid run's states (" +
                       std::to_string(rigid[0].sample_t.size()) + " samples)",
                   rigid[0].sample_t.size() >= 8 && same_shot == 0.0, "max |difference| " + std::to_string(same_shot));

  std::vector<std::vector<double>> level_rows, compare_rows;
  std::vector<std::string> columns = {"level",  "coupled",          "config",           "elements_penetrator", "elements_sabot",
                                      "rtol",   "stiffness_factor", "bearing_stiffness", "scored"};
  for (const auto& q : kScored) columns.push_back(q);
  for (const auto& q : kReported) columns.push_back(q);
  columns.push_back("steps");
  columns.push_back("cpu_s");
  std::vector<std::string> names;
  for (size_t i = 0; i < levels.size(); ++i) {
    const CaseSpec cc = AtLevel(configs[static_cast<size_t>(levels[i].config)], levels[i], true);
    names.push_back(LevelName(levels[i], cc));
    for (int which = 0; which < 2; ++which) {
      const Fired& f = which ? coupled[i] : rigid[i];
      const CaseSpec c = which ? cc : AtLevel(configs[kTwoBearings], levels[i], false);
      report.CheckTrue(std::string(which ? "coupled" : "rigid") + " run at " + names[i] + " reaches shot exit", f.ok, "");
      std::vector<double> row{static_cast<double>(i),
                              static_cast<double>(which),
                              static_cast<double>(levels[i].config),
                              static_cast<double>(c.parts[0].elements),
                              static_cast<double>(c.parts[1].elements),
                              c.solver.rtol,
                              which ? cc.barrel.material.youngs_modulus_pa / kGunSteelE_pa : 0.0,
                              which ? cc.barrel.bearings.front().stiffness : 0.0,
                              levels[i].scored ? 1.0 : 0.0};
      for (const auto& q : kScored) row.push_back(f.at_exit.count(q) ? f.at_exit.at(q) : NAN);
      for (const auto& q : kReported) row.push_back(f.at_exit.count(q) ? f.at_exit.at(q) : NAN);
      row.push_back(static_cast<double>(f.steps));
      row.push_back(f.cpu_s);
      level_rows.push_back(row);
    }
  }
  WriteCsv(args.out_dir + "/levels.csv", columns, level_rows);

  std::printf("%-24s %-44s %14s %14s %11s %11s\n", "parameter", "level", "rigid", "coupled", "diff %", "limit %");
  for (size_t i = 0; i < levels.size(); ++i) {
    if (!rigid[i].ok || !coupled[i].ok) continue;
    for (const auto& q : kScored) {
      const double a = rigid[i].at_exit.at(q), b = coupled[i].at_exit.at(q);
      // 1 % of the rigid run's value, with a floor for a value near zero on this round: 1 % of
      // a tenth of its kind's size (models/output/launch_scale.h: max(|pitch rate|, |yaw
      // rate|) for the rates, max(|bounce velocity y|, |z|) for those, max(|pitch|, |yaw|)),
      // i.e. 1e-3 of the largest motion of that kind on the round. A value below a tenth of its
      // kind is a small component of that motion, whose relative error would be judged against
      // a near-zero (at N/2 the bounce velocity y is 3.5 mm/s beside 89 mm/s in z).
      const double kind = LaunchParameterScale(q, rigid[i].at_exit).value;
      const double limit = 0.01 * std::max(std::abs(a), 0.1 * kind);
      const double diff = b - a;
      std::printf("%-24s %-44s %14.7g %14.7g %+11.4f %11.4f%s\n", q.c_str(), names[i].c_str(), a, b,
                  100 * diff / std::max(std::abs(a), 1e-300), 100 * limit / std::max(std::abs(a), 1e-300),
                  levels[i].scored ? "" : (std::abs(diff) <= limit ? "  (not scored: within)" : "  (not scored: OUTSIDE)"));
      compare_rows.push_back({static_cast<double>(i), static_cast<double>(&q - kScored.data()), a, b, diff, limit,
                              static_cast<double>(levels[i].config),
                              configs[static_cast<size_t>(levels[i].config)].barrel.material.youngs_modulus_pa / kGunSteelE_pa *
                                  levels[i].stiffness_factor,
                              levels[i].bearing_factor, levels[i].scored ? 1.0 : 0.0, levels[i].gravity ? 1.0 : 0.0});
      if (levels[i].scored) report.CheckLess("|coupled − rigid| " + q + " at " + names[i], std::abs(diff), limit, "");
    }
    for (const auto& q : kReported)
      std::printf("%-24s %-44s %14.7g %14.7g %+11.4f   (not scored)\n", q.c_str(), names[i].c_str(),
                  rigid[i].at_exit.at(q), coupled[i].at_exit.at(q),
                  100 * (coupled[i].at_exit.at(q) - rigid[i].at_exit.at(q)) / std::abs(rigid[i].at_exit.at(q)));
  }
  WriteCsv(args.out_dir + "/compare.csv",
           {"level", "parameter_index", "rigid", "coupled", "difference", "limit", "config", "e_factor", "bearing_factor",
            "scored", "gravity"},
           compare_rows);
  for (size_t i = 0; i < levels.size(); ++i)
    std::printf("level %-44s CPU s: rigid %.2f (%ld steps), coupled %.2f (%ld steps)\n", names[i].c_str(), rigid[i].cpu_s,
                rigid[i].steps, coupled[i].cpu_s, coupled[i].steps);

  // The force comparison at the first level of each configuration (the rigid run's samples).
  std::vector<std::vector<double>> force_rows;
  for (const int config : {kTwoBearings, kDistributed}) {
    size_t first = 0;
    while (levels[first].config != config) ++first;
    const auto force = ForceDifference(AtLevel(configs[static_cast<size_t>(config)], levels[first], true),
                                       AtLevel(configs[kTwoBearings], levels[first], false), rigid[0]);
    double max_f = 0, max_m = 0;
    for (const auto& r : force) {
      std::printf("%s, force at t = %.3f ms: coupled − rigid net (%+.3g, %+.3g) N, max nodal |Δf| %.3g N, |Δm| %.3g N m; rigid net load (%+.4g, %+.4g) N\n",
                  names[first].c_str(), 1e3 * r[0], r[1], r[2], r[3], r[4], r[5], r[6]);
      max_f = std::max(max_f, r[3]);
      max_m = std::max(max_m, r[4]);
      force_rows.push_back(r);
      force_rows.back().insert(force_rows.back().begin(), static_cast<double>(config));
    }
    const std::string at = " (" + names[first] + ")";
    report.CheckTrue("force comparison at the rigid run's states (samples)" + at, force.size() >= 8, std::to_string(force.size()));
    // The two models' force on the shot at one shot state, the barrel straight and at rest,
    // must be the same law (the band force law against a wall, models/contact/band_force_law.h)
    // up to round-off: forces of up to ~1e5 N (the driving band's seat and interference, the
    // base pressure) summed in a different order differ by ~1e-11 N. The limit, 1e-6 N (and
    // N m), is 1e5 times that and 1e-9 of the ~1 kN net transverse load; a barrel at its
    // drooped place instead (E × 1000 under gravity, 1.5 µm at the muzzle) gives 100–5600 N.
    report.CheckLess("max nodal |f_coupled − f_rigid| on the shot at equal states" + at, max_f, 1e-6, "N");
    report.CheckLess("max nodal |m_coupled − m_rigid| on the shot at equal states" + at, max_m, 1e-6, "N m");
  }
  WriteCsv(args.out_dir + "/force_difference.csv",
           {"config", "t", "net_force_difference_y_N", "net_force_difference_z_N", "max_nodal_force_difference_N",
            "max_nodal_moment_difference_N_m", "rigid_net_load_y_N", "rigid_net_load_z_N"},
           force_rows);
  return report.Finish();
}
