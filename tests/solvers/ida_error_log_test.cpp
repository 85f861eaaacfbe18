// The opt-in IDA local-error log (SHOTDYN_IDA_ERROR_LOG, solvers/ida/ida_solver.cpp): it must
// not change the solution (it steps IDA one step at a time and interpolates the outputs, as
// IDA_NORMAL does internally), and it must record one block of rows per accepted step.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "solvers/solver_factory.h"
#include "tests/solvers/test_helpers.h"
#include "tests/solvers/test_systems.h"

namespace shotdyn::test {
namespace {

SolverOptions Tolerances() {
  SolverOptions options;
  options.rtol = 1e-6;
  options.atol_position_m = 1e-8;
  options.atol_velocity_m_s = 1e-8;
  return options;
}

SolverSummary RunBank(Trajectory& trajectory) {
  const OscillatorBank bank({2.0 * std::numbers::pi, 3.0, 10.0}, 0.05, {1.0, 0.5, -0.2}, {0.0, 1.0, 0.3});
  auto solver = CreateSolver("ida-klu", Tolerances());
  return Integrate(*solver, bank, OutputTimes(0.0, 2.0, 40), trajectory);
}

TEST(IdaErrorLogTest, LoggingLeavesTheSolutionAndRecordsEveryStep) {
  Trajectory plain;
  const SolverSummary plain_summary = RunBank(plain);
  ASSERT_TRUE(plain_summary.Succeeded()) << plain_summary.message;

  const std::filesystem::path path = std::filesystem::temp_directory_path() / "shotdyn_ida_error_log_test.csv";
  ::setenv("SHOTDYN_IDA_ERROR_LOG", path.c_str(), 1);
  ::setenv("SHOTDYN_IDA_ERROR_TOP", "2", 1);
  Trajectory logged;
  const SolverSummary logged_summary = RunBank(logged);
  ::unsetenv("SHOTDYN_IDA_ERROR_LOG");
  ::unsetenv("SHOTDYN_IDA_ERROR_TOP");
  ASSERT_TRUE(logged_summary.Succeeded()) << logged_summary.message;

  // Same step sequence, so the same steps; outputs by the same interpolation (IDAGetDky).
  // 1e-12 allows for rounding in a differently ordered interpolation sum on O(1) values.
  EXPECT_EQ(logged_summary.steps, plain_summary.steps);
  ASSERT_EQ(logged.t.size(), plain.t.size());
  for (size_t k = 0; k < plain.t.size(); ++k) {
    EXPECT_DOUBLE_EQ(logged.t[k], plain.t[k]);
    for (size_t i = 0; i < plain.y[k].size(); ++i) EXPECT_NEAR(logged.y[k][i], plain.y[k][i], 1e-12) << k << ' ' << i;
  }

  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "step,t_s,h_s,order,rank,component,weighted_error,y,wrms");
  std::set<long> steps;
  long rows = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::vector<std::string> f;
    for (std::string s; std::getline(fields, s, ',');) f.push_back(s);
    ASSERT_EQ(f.size(), 9U) << line;
    steps.insert(std::stol(f[0]));
    ++rows;
    // The largest of the six weighted errors is at least their RMS (sqrt 6 times it at most).
    if (f[4] == "0") {
      EXPECT_GE(std::stod(f[6]), std::stod(f[8]) * (1 - 1e-9)) << line;
      EXPECT_LE(std::stod(f[6]), std::stod(f[8]) * std::sqrt(6.0) * (1 + 1e-9)) << line;
    }
  }
  EXPECT_EQ(static_cast<long>(steps.size()), logged_summary.steps);  // every accepted step
  EXPECT_EQ(rows, 2 * logged_summary.steps);                        // the top 2 of each
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace shotdyn::test
