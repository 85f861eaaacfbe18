// V3 column check. See column.toml for what it shows.
//
// For P/Pcr = 0, 0.25, 0.5, 0.75 (and 0.9 in full mode): end load −P e_x on the last
// node, state = exact compressed equilibrium (every node's x scaled by 1 − P/EA about
// node 0, at rest), static residual checked, first bending frequency from the
// linearisation (models/analysis/modal.h NaturalFrequenciesHz), ratio to P = 0 on the
// same mesh, against the analytic sqrt(1 - P/Pcr).
// Writes column.csv (P/Pcr, P, f1, ratio, analytic ratio, residual/P).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "models/analysis/modal.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

constexpr double kPi = std::numbers::pi;

/// Uniform axial compression by the factor (1 − strain) about node 0, at rest:
/// the model's initial (stress-free, straight) state with every node's x scaled.
void CompressedState(const ShotModel& model, double strain, std::vector<double>& y, std::vector<double>& yp) {
  y.assign(static_cast<size_t>(model.Size()), 0.0);
  yp.assign(y.size(), 0.0);
  model.InitialState(0.0, y, yp);
  const size_t x0 = static_cast<size_t>(node_offset::kPosition);
  const double base = y[x0];
  for (int g = 0; g < model.NodeCount(); ++g) {
    const size_t o = static_cast<size_t>(g) * kNodeStateSize;
    y[o + x0] = base + (1.0 - strain) * (y[o + x0] - base);
    for (int k = 0; k < 3; ++k) {
      y[o + node_offset::kVelocity + k] = 0.0;
      y[o + node_offset::kAngularVelocity + k] = 0.0;
    }
  }
  std::fill(yp.begin(), yp.end(), 0.0);  // at rest, in equilibrium: y' = 0
}

struct Point {
  double ratio_load = 0, f1_hz = 0, residual_rel = 0;
};

Point Evaluate(const CaseSpec& base, double load_ratio, double pcr, double ea) {
  CaseSpec c = base;
  const double p = load_ratio * pcr;
  c.forces[0].fx_n = -p;
  const ShotModel model(c);
  std::vector<double> y, yp;
  CompressedState(model, p / ea, y, yp);
  // Static equilibrium: the force (v) and moment (ω) rows of every free component.
  // Rows of held components carry the pin reactions λ (zero in this state), so they
  // are skipped: node 0 (all three) and the last node's y, z.
  std::vector<double> r(y.size());
  (void)model.Residual(0.0, y, yp, r);
  const int last = model.NodeCount() - 1;
  double worst = 0;
  for (int g = 0; g < model.NodeCount(); ++g)
    for (int k = 0; k < 3; ++k) {
      const size_t o = static_cast<size_t>(g) * kNodeStateSize;
      const bool held = g == 0 || (g == last && k > 0);
      if (!held) worst = std::max(worst, std::abs(r[o + node_offset::kVelocity + k]));
      worst = std::max(worst, std::abs(r[o + node_offset::kAngularVelocity + k]) / PartLength(c.parts[0]));
    }
  Point pt;
  pt.ratio_load = load_ratio;
  pt.residual_rel = worst / std::max(p, pcr);  // relative to P (to Pcr for P = 0); moments per unit length
  // Rigid spin about the axis is free (~0 Hz, below 1 Hz); 1e-6 merges the y/z pair.
  const std::vector<double> f = DistinctFrequencies(NaturalFrequenciesHz(model, y, yp, 1.0), 1e-6);
  pt.f1_hz = f.empty() ? std::nan("") : f[0];
  return pt;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "column/column.toml");
  const PartSpec& part = base.parts[0];
  const double length = PartLength(part), d = part.sections[0].outer_diameter_m;
  const double e = part.material.youngs_modulus_pa;
  const double area = kPi * d * d / 4, inertia = kPi * std::pow(d, 4) / 64;
  const double pcr = kPi * kPi * e * inertia / (length * length);  // Euler load, pinned-pinned
  std::printf("Pcr = pi^2 EI / L^2 = %.4f N, EA = %.4g N\n", pcr, e * area);
  Report report("column");

  std::vector<double> ratios = {0.0, 0.25, 0.5, 0.75};
  if (!args.quick) ratios.push_back(0.9);
  std::vector<Point> pts(ratios.size());
  std::vector<std::function<void()>> jobs;
  for (size_t i = 0; i < ratios.size(); ++i)
    jobs.push_back([&, i] { pts[i] = Evaluate(base, ratios[i], pcr, e * area); });
  RunParallel(std::move(jobs));

  const double f0 = pts[0].f1_hz;
  std::vector<std::vector<double>> rows;
  for (const Point& pt : pts) {
    const double analytic = std::sqrt(1 - pt.ratio_load);
    std::printf("P/Pcr = %.2f: f1 = %.5f Hz, ratio %.5f, analytic %.5f, max |static residual| / P = %.3g\n",
                pt.ratio_load, pt.f1_hz, pt.f1_hz / f0, analytic, pt.residual_rel);
    rows.push_back({pt.ratio_load, pt.ratio_load * pcr, pt.f1_hz, pt.f1_hz / f0, analytic, pt.residual_rel});
    char what[96];
    std::snprintf(what, sizeof what, "static residual / P at P/Pcr = %.2f", pt.ratio_load);
    // The state is the exact equilibrium of the discrete model (uniform strain, straight):
    // what remains is the round-off of u = l − l0, eps / strain ≈ 2e-16 / 1.5e-5 ≈ 1e-11
    // relative (measured 9e-11 at every load); 1e-9 is far above that and far below any
    // real imbalance (a wrong strain sign or scaling about the wrong node gives ~1).
    report.CheckLess(what, pt.residual_rel, 1e-9, "");
    if (pt.ratio_load > 0) {
      std::snprintf(what, sizeof what, "f1(P)/f1(0) at P/Pcr = %.2f", pt.ratio_load);
      // 2 %: the formula is for an Euler-Bernoulli column; the model's chord-only
      // geometric stiffness overestimates Pcr by O(h²), ≈ 0.32 % at 16 elements, so
      // ≈ 0.03 % at 50 (docs/theory.md 3.5), shifting the ratio at 0.75 Pcr by ≈ 0.05 %;
      // shear and rotary inertia change it by ~r²k² ≈ 6e-5; the axial shortening
      // P/EA < 5e-5 changes L by as little.
      report.Check(what, pt.f1_hz / f0, analytic, 0.02, "");
    }
  }
  WriteCsv(args.out_dir + "/column.csv",
           {"load_ratio", "load_n", "f1_hz", "frequency_ratio", "analytic_ratio", "static_residual_rel"}, rows);
  return report.Finish();
}
