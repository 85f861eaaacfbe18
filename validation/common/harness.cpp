#include "validation/common/harness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <thread>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "lib/io/case_reader.h"
#include "lib/io/csv_writer.h"
#include "solvers/solver_factory.h"

namespace shotdyn::validation {

CheckArgs ParseArgs(int argc, char** argv) {
  CheckArgs a;
  a.source_dir = SHOTDYN_VALIDATION_DIR;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) a.quick = true;
    else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) a.out_dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--out DIR]\n", argv[0]);
      std::exit(2);
    }
  }
  std::filesystem::create_directories(a.out_dir);
  return a;
}

CaseSpec LoadCase(const CheckArgs& args, const std::string& relative_path) {
  return ReadCaseFile(args.source_dir + "/" + relative_path, SolverNames());
}

SolverSummary Simulate(const CaseSpec& spec, const ShotModel& model, double interval_s, const StateObserver& observe) {
  std::vector<double> y0(static_cast<size_t>(model.Size())), yp0(y0.size());
  model.InitialState(0.0, y0, yp0);
  std::vector<double> times;
  const long n = std::lround(spec.run.t_end_s / interval_s);
  for (long i = 1; i <= n; ++i) times.push_back(std::min(spec.run.t_end_s, static_cast<double>(i) * interval_s));
  auto solver = CreateSolver(spec.run.solver, spec.solver);
  return solver->Solve(model, 0.0, y0, yp0, times, [&](double t, std::span<const double> y, std::span<const double>) {
    observe(t, y);
    return true;
  });
}

void RunParallel(std::vector<std::function<void()>> jobs, int threads) {
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&] {
      for (size_t i = next++; i < jobs.size(); i = next++) jobs[i]();
    });
  for (auto& t : pool) t.join();
}

namespace {

/// The model linearised at (y, yp) as A y' + B y = 0 (A = ∂F/∂y', B = ∂F/∂y, dense), with
/// the multipliers and every component a multiplier couples to removed (a pinned component is
/// held, so it carries no mode).
struct Linearisation {
  Eigen::MatrixXd a, b;
};

Linearisation FreeLinearisation(const ShotModel& model, std::span<const double> y, std::span<const double> yp) {
  const int n = model.Size();
  const auto nnz = static_cast<size_t>(model.JacobianPattern().NonZeros());
  std::vector<double> j0(nnz), j1(nnz);
  (void)model.Jacobian(0.0, y, yp, 0.0, j0);
  (void)model.Jacobian(0.0, y, yp, 1.0, j1);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n), a = Eigen::MatrixXd::Zero(n, n);
  const auto& p = model.JacobianPattern();
  for (CscPattern::Index c = 0; c < n; ++c)
    for (auto k = p.ColumnPointers()[static_cast<size_t>(c)]; k < p.ColumnPointers()[static_cast<size_t>(c) + 1]; ++k) {
      const auto r = p.RowIndices()[static_cast<size_t>(k)];
      b(r, c) += j0[static_cast<size_t>(k)];
      a(r, c) += j1[static_cast<size_t>(k)] - j0[static_cast<size_t>(k)];
    }
  // Keep the components that are free: drop multipliers and every position/velocity
  // component a multiplier couples to (a pinned component is held, so it carries no mode).
  std::vector<bool> keep(static_cast<size_t>(n), true);
  for (int i = 0; i < n; ++i)
    if (model.IsAlgebraic(i)) {
      keep[static_cast<size_t>(i)] = false;
      for (int r = 0; r < n; ++r)
        if (!model.IsAlgebraic(r) && (b(r, i) != 0.0 || b(i, r) != 0.0)) keep[static_cast<size_t>(r)] = false;
    }
  std::vector<int> idx;
  for (int i = 0; i < n; ++i)
    if (keep[static_cast<size_t>(i)]) idx.push_back(i);
  const auto m = static_cast<Eigen::Index>(idx.size());
  Linearisation lin{Eigen::MatrixXd(m, m), Eigen::MatrixXd(m, m)};
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      lin.a(i, j) = a(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
      lin.b(i, j) = b(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
    }
  return lin;
}

}  // namespace

std::vector<double> NaturalFrequenciesHz(const ShotModel& model, std::span<const double> y,
                                         std::span<const double> yp, double min_hz) {
  const Linearisation lin = FreeLinearisation(model, y, yp);
  const Eigen::MatrixXd& ar = lin.a;
  const Eigen::MatrixXd& br = lin.b;
  const Eigen::Index m = ar.rows();
  // A y' + B y = 0, y = e^{st}:  s = eig(−A⁻¹ B);  f = |Im s| / 2π.
  const Eigen::MatrixXd sys = -ar.partialPivLu().solve(br);
  Eigen::EigenSolver<Eigen::MatrixXd> es(sys, false);
  std::vector<double> f;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double im = es.eigenvalues()(i).imag();
    if (im > 2 * std::numbers::pi * min_hz) f.push_back(im / (2 * std::numbers::pi));
  }
  std::sort(f.begin(), f.end());
  return f;
}

std::vector<double> LowNaturalFrequenciesHz(const ShotModel& model, std::span<const double> y,
                                            std::span<const double> yp, double min_hz, double shift_hz) {
  const Linearisation lin = FreeLinearisation(model, y, yp);
  const Eigen::MatrixXd& ar = lin.a;
  const Eigen::MatrixXd& br = lin.b;
  const Eigen::Index m = ar.rows();
  // (A s + B) v = 0  ⇔  −(B + σA)⁻¹ A v = v / (s − σ).
  const double sigma = 2 * std::numbers::pi * shift_hz;
  const Eigen::MatrixXd sys = -(br + sigma * ar).partialPivLu().solve(ar);
  Eigen::EigenSolver<Eigen::MatrixXd> es(sys, false);
  std::vector<double> f;
  for (Eigen::Index i = 0; i < m; ++i) {
    const std::complex<double> mu = es.eigenvalues()(i);
    if (std::abs(mu) == 0.0) continue;  // infinite s: no mode
    const double im = (sigma + 1.0 / mu).imag();
    if (im > 2 * std::numbers::pi * min_hz) f.push_back(im / (2 * std::numbers::pi));
  }
  std::sort(f.begin(), f.end());
  return f;
}

std::vector<double> DistinctFrequencies(const std::vector<double>& f, double rel_tol) {
  std::vector<double> out;
  for (double v : f)
    if (out.empty() || std::abs(v - out.back()) > rel_tol * v) out.push_back(v);
  return out;
}

void Report::Check(const std::string& what, double computed, double reference, double rel_tol, const std::string& unit) {
  const double err = std::abs(computed - reference) / std::abs(reference);
  const bool ok = err <= rel_tol;
  (ok ? passed_ : failed_)++;
  std::printf("%s  %s: %s computed %.6g %s, reference %.6g %s, error %.3g%% (limit %.3g%%)\n", ok ? "PASS" : "FAIL",
              name_.c_str(), what.c_str(), computed, unit.c_str(), reference, unit.c_str(), 100 * err, 100 * rel_tol);
}

void Report::CheckLess(const std::string& what, double value, double limit, const std::string& unit) {
  const bool ok = value < limit;
  (ok ? passed_ : failed_)++;
  std::printf("%s  %s: %s = %.3g %s (limit %.3g %s)\n", ok ? "PASS" : "FAIL", name_.c_str(), what.c_str(), value,
              unit.c_str(), limit, unit.c_str());
}

void Report::CheckAtLeast(const std::string& what, double value, double limit, const std::string& unit) {
  const bool ok = value >= limit;
  (ok ? passed_ : failed_)++;
  std::printf("%s  %s: %s = %.3g %s (at least %.3g %s)\n", ok ? "PASS" : "FAIL", name_.c_str(), what.c_str(), value,
              unit.c_str(), limit, unit.c_str());
}

void Report::CheckTrue(const std::string& what, bool ok, const std::string& detail) {
  (ok ? passed_ : failed_)++;
  std::printf("%s  %s: %s (%s)\n", ok ? "PASS" : "FAIL", name_.c_str(), what.c_str(), detail.c_str());
}

int Report::Finish() const {
  std::printf("%s: %d passed, %d failed\n", name_.c_str(), passed_, failed_);
  return failed_ == 0 ? 0 : 1;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows) {
  CsvWriter w(path, columns);
  for (const auto& r : rows) w.WriteRow(r);
  w.Close();
}

}  // namespace shotdyn::validation
