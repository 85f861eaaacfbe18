#include "validation/common/harness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <thread>

#include "lib/solve/simulate.h"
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

SolverSummary Simulate(const CaseSpec& spec, const DaeSystem& model, double interval_s, const StateObserver& observe) {
  std::vector<double> times;
  const long n = std::lround(spec.run.t_end_s / interval_s);
  for (long i = 1; i <= n; ++i) times.push_back(std::min(spec.run.t_end_s, static_cast<double>(i) * interval_s));
  auto solver = CreateSolver(spec.run.solver, spec.solver);
  return shotdyn::Simulate(model, *solver, times, [&](double t, std::span<const double> y, std::span<const double>) {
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

std::map<std::string, double> LaunchValuesByName(const LaunchState& e) {
  return {{"t_s", e.t_s},
          {"axial_velocity_m_s", e.axial_velocity_m_s},
          {"pitch_rad", e.pitch_rad},
          {"yaw_rad", e.yaw_rad},
          {"pitch_rate_rad_s", e.pitch_rate_rad_s},
          {"yaw_rate_rad_s", e.yaw_rate_rad_s},
          {"bounce_y_m", e.bounce_y_m},
          {"bounce_z_m", e.bounce_z_m},
          {"bounce_velocity_y_m_s", e.bounce_velocity_y_m_s},
          {"bounce_velocity_z_m_s", e.bounce_velocity_z_m_s},
          {"spin_rate_rad_s", e.spin_rate_rad_s},
          {"bend_m", e.bend_m}};
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows) {
  CsvWriter w(path, columns);
  for (const auto& r : rows) w.WriteRow(r);
  w.Close();
}

SolidCylinder SolidCylinderOf(const PartSpec& part) {
  SolidCylinder c;
  c.length_m = PartLength(part);
  c.diameter_m = part.sections.at(0).outer_diameter_m;
  const double l = c.length_m, d = c.diameter_m, n = part.elements;
  c.mass_kg = part.material.density_kg_m3 * std::numbers::pi * d * d / 4 * l;
  c.axial_kg_m2 = c.mass_kg * d * d / 8;
  c.transverse_kg_m2 = c.mass_kg * l * l / 12 + c.mass_kg * d * d / 16;
  c.transverse_lumped_kg_m2 = c.mass_kg * l * l / 12 * (1 + 2.0 / (n * n)) + c.mass_kg * d * d / 16;
  return c;
}

}  // namespace shotdyn::validation
