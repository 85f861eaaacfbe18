// V2 modal check. See modal.toml for what it shows.
//
// The model is linearised at its initial state (at rest, straight, stress-free) with
// the library's NaturalFrequenciesHz (models/analysis/modal.h: dense, by shift-invert, for
// full accuracy on the low modes); the y/z pairs of the round rod are merged. The
// references below are the continuum formulas, computed here independently of the model.
// Rigid-body and quaternion-norm modes are ~0 Hz and fall below min_hz; axial and
// torsion modes are above 1.5 kHz, so the three lowest distinct frequencies above
// min_hz are the first three bending modes.
// Writes frequencies.csv (case, mode, computed, reference, error) and
// convergence.csv (elements, error of pinned-pinned modes 1-3, observed orders).

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>

#include "models/analysis/modal.h"
#include "validation/common/harness.h"

using namespace shotdyn;
using namespace shotdyn::validation;

namespace {

constexpr double kPi = std::numbers::pi;
// Rigid-body modes (and the |q| modes) come out at round-off level, far below 1 Hz;
// the lowest elastic mode here is 20 Hz.
constexpr double kMinHz = 1.0;

struct Rod {
  double length, diameter, e, g, rho;
  double Area() const { return kPi * diameter * diameter / 4; }
  double Inertia() const { return kPi * std::pow(diameter, 4) / 64; }
};

Rod RodOf(const CaseSpec& c) {
  const PartSpec& p = c.parts[0];
  return {PartLength(p), p.sections[0].outer_diameter_m, p.material.youngs_modulus_pa, p.material.shear_modulus_pa,
          p.material.density_kg_m3};
}

/// Free-free Euler-Bernoulli: ω = (βL)² √(EI/(ρA L⁴)), roots of cos βL cosh βL = 1.
double FreeFreeHz(const Rod& r, int mode) {
  const double bl[] = {4.73004, 7.85320, 10.99561};
  const double b = bl[mode - 1];
  return b * b * std::sqrt(r.e * r.Inertia() / (r.rho * r.Area() * std::pow(r.length, 4))) / (2 * kPi);
}

/// Timoshenko pinned-pinned, k = nπ/L, κ = 6(1+ν)/(7+6ν), ν = E/2G − 1:
/// (ρ²I/κG) ω⁴ − [ρA + ρI k²(1 + E/κG)] ω² + EI k⁴ = 0, lower root in ω².
double PinnedTimoshenkoHz(const Rod& r, int mode) {
  const double nu = r.e / (2 * r.g) - 1, kappa = 6 * (1 + nu) / (7 + 6 * nu);
  const double k = mode * kPi / r.length, i = r.Inertia();
  const double a = r.rho * r.rho * i / (kappa * r.g);
  const double b = r.rho * r.Area() + r.rho * i * k * k * (1 + r.e / (kappa * r.g));
  const double c = r.e * i * std::pow(k, 4);
  // Lower root, written as 2c / (b + √(b² − 4ac)) to avoid cancellation.
  const double w2 = 2 * c / (b + std::sqrt(b * b - 4 * a * c));
  return std::sqrt(w2) / (2 * kPi);
}

/// Pinned-pinned Euler-Bernoulli ωₙ = k²√(EI/ρA), for the size of the Timoshenko correction.
double PinnedEulerHz(const Rod& r, int mode) {
  const double k = mode * kPi / r.length;
  return k * k * std::sqrt(r.e * r.Inertia() / (r.rho * r.Area())) / (2 * kPi);
}

std::vector<double> BendingHz(const CaseSpec& c) {
  const ShotModel model(c);
  std::vector<double> y(static_cast<size_t>(model.Size())), yp(y.size());
  model.InitialState(0.0, y, yp);
  // Shift-invert (NaturalFrequenciesHz): the plain eigenvalues of −A⁻¹B lose ~1e-5-3e-4
  // relative accuracy on these low modes (their y/z pairs split by that much), which would
  // hide the discretisation error of fine meshes. The y and z planes then agree to ~1e-10;
  // 1e-6 merges them and is far below the 1.8x spacing of the modes.
  std::vector<double> f = DistinctFrequencies(NaturalFrequenciesHz(model, y, yp, kMinHz), 1e-6);
  if (f.size() > 3) f.resize(3);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const CheckArgs args = ParseArgs(argc, argv);
  const CaseSpec base = LoadCase(args, "modal/modal.toml");
  const Rod rod = RodOf(base);
  Report report("modal");

  CaseSpec free_case = base;
  free_case.pins.clear();
  const std::vector<int> meshes = args.quick ? std::vector<int>{5, 10, 20, 40} : std::vector<int>{5, 10, 20, 40, 80};

  std::mutex mu;
  std::vector<double> ff, pp;
  std::map<int, std::vector<double>> conv;
  std::vector<std::function<void()>> jobs;
  jobs.push_back([&] { ff = BendingHz(free_case); });
  jobs.push_back([&] { pp = BendingHz(base); });
  for (int n : meshes)
    jobs.push_back([&, n] {
      CaseSpec c = base;
      c.parts[0].elements = n;
      std::vector<double> f = BendingHz(c);
      std::lock_guard<std::mutex> lock(mu);
      conv[n] = std::move(f);
    });
  RunParallel(std::move(jobs));

  std::vector<std::vector<double>> rows;
  const int n50 = base.parts[0].elements;
  report.CheckTrue("three bending modes found (free-free and pinned-pinned)", ff.size() == 3 && pp.size() == 3,
                   std::to_string(ff.size()) + " and " + std::to_string(pp.size()));
  for (int m = 1; m <= 3 && m <= static_cast<int>(ff.size()); ++m) {
    const double ref = FreeFreeHz(rod, m);
    // 1 %: the reference is Euler-Bernoulli; shear and rotary inertia (present in the model)
    // lower mode m by ≈ (βL r/L)²·(1+E/κG)/2 ≈ 0.01 %, 0.04 %, 0.08 % for L/D = 100, and the
    // lumped-mass discretisation error at 50 elements is ≈ 0.1-0.3 % (O(h²), part (c)).
    report.Check("free-free bending mode " + std::to_string(m) + ", " + std::to_string(n50) + " elements",
                 ff[static_cast<size_t>(m - 1)], ref, 0.01, "Hz");
    rows.push_back({0, static_cast<double>(m), ff[static_cast<size_t>(m - 1)], ref,
                    ff[static_cast<size_t>(m - 1)] / ref - 1});
  }
  for (int m = 1; m <= 3 && m <= static_cast<int>(pp.size()); ++m) {
    const double ref = PinnedTimoshenkoHz(rod, m);
    std::printf("pinned-pinned mode %d: Timoshenko %.5f Hz, Euler-Bernoulli %.5f Hz (correction %.3f %%)\n", m, ref,
                PinnedEulerHz(rod, m), 100 * (1 - ref / PinnedEulerHz(rod, m)));
    // 1 %: the model's discretisation error at 50 elements is O(h²) ≈ 0.01-0.1 % (part (c));
    // the reference already contains shear and rotary inertia.
    report.Check("pinned-pinned bending mode " + std::to_string(m) + ", " + std::to_string(n50) + " elements",
                 pp[static_cast<size_t>(m - 1)], ref, 0.01, "Hz");
    rows.push_back({1, static_cast<double>(m), pp[static_cast<size_t>(m - 1)], ref,
                    pp[static_cast<size_t>(m - 1)] / ref - 1});
  }
  WriteCsv(args.out_dir + "/frequencies.csv", {"pinned", "mode", "computed_hz", "reference_hz", "rel_error"}, rows);

  // (c) Convergence of the pinned-pinned modes against the Timoshenko reference.
  rows.clear();
  std::map<int, std::vector<double>> err;
  for (auto& [n, f] : conv) {
    std::vector<double> e(3, std::nan(""));
    for (size_t m = 0; m < 3 && m < f.size(); ++m)
      e[m] = std::abs(f[m] - PinnedTimoshenkoHz(rod, static_cast<int>(m) + 1)) / PinnedTimoshenkoHz(rod, static_cast<int>(m) + 1);
    err[n] = e;
  }
  std::printf("%8s %12s %12s %12s %8s %8s %8s\n", "elements", "err mode 1", "err mode 2", "err mode 3", "order 1",
              "order 2", "order 3");
  for (auto& [n, e] : err) {
    std::vector<double> order(3, std::nan(""));
    if (err.count(2 * n))
      for (size_t m = 0; m < 3; ++m) order[m] = std::log2(e[m] / err[2 * n][m]);
    std::printf("%8d %12.4e %12.4e %12.4e %8.3f %8.3f %8.3f\n", n, e[0], e[1], e[2], order[0], order[1], order[2]);
    rows.push_back({static_cast<double>(n), e[0], e[1], e[2], order[0], order[1], order[2]});
  }
  WriteCsv(args.out_dir + "/convergence.csv",
           {"elements", "error_mode1", "error_mode2", "error_mode3", "order_mode1", "order_mode2", "order_mode3"}, rows);
  // Lumped mass with the element's exact (cubic, Timoshenko) static stiffness: the
  // lumping is a trapezoidal quadrature of the kinetic energy, O(h²) in general (order 2;
  // 1.8 leaves room for higher-order terms at N = 10-20; the free-free error at 50
  // elements, ~0.15 %, is of that size). For pinned-pinned the leading h² term of the
  // Euler-Maclaurin expansion vanishes for the translational mass (the integrand sin² kx
  // has zero slope at both ends), so the observed order is ~4 on coarse meshes and falls
  // towards 2 as a small remaining h² term takes over (measured 3.65 at 10 -> 20, 2.45 at
  // 40 -> 80). ≥ 1.8 is the bound any lumped-mass beam must meet, not a tight one.
  const double order1 = std::log2(err.at(10)[0] / err.at(20)[0]);
  report.CheckAtLeast("observed order of mode 1, N = 10 -> 20", order1, 1.8, "");
  return report.Finish();
}
