// V1 whirl check (paper section 3, Figs 1-3). See whirl.toml for what it shows.
//
// 1. Driven sweep: spin held constant by the drive; the peak of the mid-span
//    amplitude against spin speed must lie within 3% of the analytic first
//    whirling speed, with 10 and with 50 elements.
// 2. Free sweep: initial spin only. Near the critical speed the spin falls and
//    the amplitude stays limited; H_x (about the bore axis) and energy conserved.
// Writes sweep_driven.csv, sweep_free.csv, orbit_<N>el_<f>hz.csv, free_history_20hz.csv.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>

#include "models/shot/diagnostics.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

struct RunOut {
  double speed_hz = 0, max_amp_m = 0, min_spin_ratio = 1, max_e_err = 0, max_h_err = 0;
  long steps = 0;
  double wall_s = 0;
  bool ok = false;
  std::vector<std::vector<double>> history;  // t, y, z (mid node), spin rate, energy, H_x
};

RunOut RunOne(const CaseSpec& base, int elements, double speed_hz, bool driven, bool keep_history,
              double free_rtol = 1e-8) {
  CaseSpec c = base;
  c.parts[0].elements = elements;
  const double omega = kTwoPi * speed_hz;
  c.initial.spin_rate_rad_s = omega;
  if (driven) {
    c.drives[0].spin_rate_rad_s = omega;
  } else {
    c.drives.clear();
    // Tighter tolerances for the conservation check (BDF2's error, not the model's, is what drifts).
    c.solver = WithRtol(c.solver, free_rtol);
  }
  c.output.history_nodes.clear();
  const ShotModel model(c);
  const int mid = model.GlobalNode(0, elements / 2);
  RunOut r;
  r.speed_hz = speed_hz;
  double e0 = 0, h0 = 0;
  bool first = true;
  const SolverSummary s = Simulate(c, model, 1e-3, [&](double t, std::span<const double> y) {
    const Vec3<double> p = NodePosition(y, mid);
    const ShotInvariants inv = ComputeInvariants(model, y);
    const double spin = NodeSpinRate(y, model.SpinReferenceNode());
    if (first) {
      e0 = inv.TotalEnergy_j();
      h0 = inv.angular_momentum_G(0);
      first = false;
    }
    r.max_amp_m = std::max(r.max_amp_m, std::hypot(p(1), p(2)));
    r.min_spin_ratio = std::min(r.min_spin_ratio, spin / omega);
    r.max_e_err = std::max(r.max_e_err, std::abs(inv.TotalEnergy_j() - e0) / std::abs(e0));
    r.max_h_err = std::max(r.max_h_err, std::abs(inv.angular_momentum_G(0) - h0) / std::abs(h0));
    if (keep_history) r.history.push_back({t, p(1), p(2), spin, inv.TotalEnergy_j(), inv.angular_momentum_G(0)});
  });
  r.steps = s.steps;
  r.wall_s = s.wall_time_s;
  r.ok = s.Succeeded();
  if (!r.ok) std::fprintf(stderr, "run %d el %.3g Hz failed: %s\n", elements, speed_hz, s.message.c_str());
  return r;
}

/// Speed of the amplitude peak over a sweep of speeds.
double PeakSpeed(const std::vector<RunOut>& runs) { return ParabolicPeak(runs, &RunOut::speed_hz, &RunOut::max_amp_m); }

std::vector<double> Speeds(bool quick, bool fine) {
  std::vector<double> s;
  if (fine)
    for (double f = 18.5; f <= 22.01; f += 0.5) s.push_back(f);
  if (!quick || !fine)
    for (double f : {10.0, 14.0, 17.0, 24.0, 30.0, 40.0}) s.push_back(f);
  if (!quick)
    for (double f : {12.0, 16.0, 18.0, 22.5, 23.0, 26.0, 35.0}) s.push_back(f);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "whirl/whirl.toml");
  const PartSpec& part = base.parts[0];
  const double length = part.sections[0].length_m, d = part.sections[0].outer_diameter_m;
  // Thin pinned shaft: f1 = (π / 2L²) √(EI/ρA), with √(EI/ρA) = (D/4) √(E/ρ) for a solid rod.
  const double f1 = std::numbers::pi / (2 * length * length) * (d / 4) *
                    std::sqrt(part.material.youngs_modulus_pa / part.material.density_kg_m3);
  std::printf("analytic first whirling speed f1 = %.4f Hz\n", f1);
  Report report("whirl");

  std::mutex mu;
  std::map<std::pair<int, double>, RunOut> driven;
  std::vector<std::function<void()>> jobs;
  const std::vector<int> meshes = {10, 50};
  // The sweep plus the paper's orbit figures at 10, 20, 40 Hz (Figs 1-3), each speed run once.
  std::vector<double> driven_speeds = Speeds(args.quick, true);
  driven_speeds.insert(driven_speeds.end(), {10.0, 20.0, 40.0});
  std::sort(driven_speeds.begin(), driven_speeds.end());
  driven_speeds.erase(std::unique(driven_speeds.begin(), driven_speeds.end()), driven_speeds.end());
  for (int n : meshes)
    for (double f : driven_speeds)
      jobs.push_back([&, n, f] {
        const bool orbit = (f == 10.0 || f == 20.0 || f == 40.0);
        RunOut r = RunOne(base, n, f, true, orbit);
        std::lock_guard<std::mutex> lock(mu);
        driven[{n, f}] = std::move(r);
      });
  std::map<double, RunOut> free_runs;
  std::vector<double> free_speeds = Speeds(true, false);
  free_speeds.push_back(20.0);  // its history is the free-spin figure
  for (double f : free_speeds)
    jobs.push_back([&, f] {
      RunOut r = RunOne(base, 10, f, false, f == 20.0);
      std::lock_guard<std::mutex> lock(mu);
      free_runs[f] = std::move(r);
    });
  RunOut loose20;  // the same free run at the default rtol 1e-6, to show the drift is the integrator's
  jobs.push_back([&] { loose20 = RunOne(base, 10, 20.0, false, false, 1e-6); });
  RunParallel(std::move(jobs));

  std::vector<std::vector<double>> rows;
  for (int n : meshes) {
    std::vector<RunOut> runs;
    for (auto& [key, r] : driven)
      if (key.first == n) runs.push_back(r);
    std::sort(runs.begin(), runs.end(), [](const RunOut& a, const RunOut& b) { return a.speed_hz < b.speed_hz; });
    bool all_ok = true;
    for (const auto& r : runs) {
      rows.push_back({static_cast<double>(n), r.speed_hz, r.max_amp_m, static_cast<double>(r.steps), r.wall_s});
      all_ok = all_ok && r.ok;
      if (r.history.size() > 0 && (r.speed_hz == 10.0 || r.speed_hz == 20.0 || r.speed_hz == 40.0)) {
        char name[128];
        std::snprintf(name, sizeof name, "%s/orbit_%02del_%02.0fhz.csv", args.out_dir.c_str(), n, r.speed_hz);
        WriteCsv(name, {"t", "y_m", "z_m", "spin_rate_rad_s", "energy_j", "angular_momentum_x"}, r.history);
      }
    }
    report.CheckTrue("all driven runs with " + std::to_string(n) + " elements finished", all_ok, "IDA success");
    // 3%: the limit; the sweep is resolved to 0.5 Hz (2.5%) near the peak and
    // refined by a parabola, and a 1 s run resolves the resonance to about 1 Hz.
    report.Check("driven amplitude peak, " + std::to_string(n) + " elements", PeakSpeed(runs), f1, 0.03, "Hz");
  }
  WriteCsv(args.out_dir + "/sweep_driven.csv", {"elements", "speed_hz", "max_amplitude_m", "steps", "wall_s"}, rows);

  // Free spin.
  rows.clear();
  for (auto& [f, r] : free_runs)
    rows.push_back({f, r.max_amp_m, r.min_spin_ratio, r.max_e_err, r.max_h_err, static_cast<double>(r.steps)});
  WriteCsv(args.out_dir + "/sweep_free.csv",
           {"speed_hz", "max_amplitude_m", "min_spin_ratio", "max_energy_error_rel", "max_hx_error_rel", "steps"}, rows);
  const RunOut& f20 = free_runs.at(20.0);
  const RunOut& f10 = free_runs.at(10.0);
  WriteCsv(args.out_dir + "/free_history_20hz.csv", {"t", "y_m", "z_m", "spin_rate_rad_s", "energy_j", "angular_momentum_x"},
           f20.history);
  const double driven20 = driven.at({10, 20.0}).max_amp_m;
  std::printf("free spin at 20 Hz: spin falls to %.3f of its initial value, amplitude %.3g mm (driven: %.3g mm)\n",
              f20.min_spin_ratio, 1e3 * f20.max_amp_m, 1e3 * driven20);
  report.CheckLess("free spin near critical falls: min spin / initial at 20 Hz", f20.min_spin_ratio, 0.9, "");
  // Off resonance the exchange is a few percent (the centrifugal deflection grows the orbit
  // a little); at the critical speed it is far larger.
  report.CheckTrue("free spin falls far more at 20 Hz than at 10 Hz", f20.min_spin_ratio < f10.min_spin_ratio - 0.2,
                   "min spin / initial: 20 Hz " + std::to_string(f20.min_spin_ratio) + ", 10 Hz " +
                       std::to_string(f10.min_spin_ratio));
  report.CheckLess("free-spin amplitude at 20 Hz relative to driven", f20.max_amp_m / driven20, 0.5, "");
  // Conservation with pins on the axis (workless, no moment about x_G): both are
  // exact for the model, so what drifts is the integrator's error, which falls in
  // proportion to rtol (checked below). Measured at rtol 1e-8 over 10-40 revolutions:
  // ≤ 1.3e-5; the limit 5e-5 leaves margin for other machines' rounding.
  double worst_h = 0, worst_e = 0;
  for (auto& [f, r] : free_runs) {
    worst_h = std::max(worst_h, r.max_h_err);
    worst_e = std::max(worst_e, r.max_e_err);
  }
  report.CheckLess("free spin: max relative drift of H_x over all speeds", worst_h, 5e-5, "");
  report.CheckLess("free spin: max relative drift of energy over all speeds", worst_e, 5e-5, "");
  // BDF2's global error ∝ rtol: a 100× tighter rtol must cut the drift by well over 30×.
  std::printf("free 20 Hz energy drift: %.3g at rtol 1e-6, %.3g at rtol 1e-8\n", loose20.max_e_err, f20.max_e_err);
  report.CheckTrue("energy drift falls with the tolerance (integrator error, not model error)",
                   f20.max_e_err < loose20.max_e_err / 30,
                   std::to_string(loose20.max_e_err) + " -> " + std::to_string(f20.max_e_err));
  return report.Finish();
}
