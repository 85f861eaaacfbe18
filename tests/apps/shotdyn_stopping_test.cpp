// Runs of the real program that end early: an integrator failure (the step limit),
// the wall-clock limit (case key and command line), SIGINT and SIGTERM. Each exits
// with its documented code and leaves a complete, readable output folder whose
// summary.json says `"complete": false`, why, and the time reached, with history.csv
// holding every output up to that time and nothing after it.

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "lib/io/csv_table.h"
#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

using namespace std::chrono_literals;

constexpr double kOutputInterval_s = 1e-3;  // WriteRodCase's [output] interval

/// Checks an incomplete output folder: summary fields, history.csv readable (every cell a
/// finite number, t strictly increasing) and complete up to t_reached.
void ExpectIncompleteOutputs(const fs::path& out, const std::string& status, double t_end_s) {
  ASSERT_TRUE(fs::exists(out / "summary.json")) << out;
  const auto summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["complete"], false);
  EXPECT_EQ(summary["status"], status);
  EXPECT_FALSE(summary["reason"].get<std::string>().empty());
  const double t_reached = summary["t_reached_s"].get<double>();
  EXPECT_EQ(summary["t_end_s"].get<double>(), t_end_s);
  EXPECT_GT(t_reached, 0.0);
  EXPECT_LT(t_reached, t_end_s);
  EXPECT_TRUE(fs::exists(out / "case.toml"));

  CsvTableRules rules;
  rules.required_columns = {"t"};
  rules.min_rows = 1;
  const CsvTable history = ParseCsvTable(ReadText(out / "history.csv"), "history.csv", rules);  // throws if unreadable
  const std::vector<double>& t = history.Column("t");
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_LE(t.back(), t_reached);
  // Complete up to t_reached: the last row is the last output time not after it. Output
  // times are i·interval, so at most one interval (plus rounding) separates them.
  EXPECT_GT(t.back(), t_reached - kOutputInterval_s * (1 + 1e-9)) << "t_reached " << t_reached;
  EXPECT_EQ(static_cast<double>(history.RowCount()), std::round(t.back() / kOutputInterval_s) + 1);
  EXPECT_EQ(summary["results"]["t_final_s"].get<double>(), t.back());

  // Nothing left half-written beside the folder.
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(ShotdynStopping, StepLimitIsASolverFailureWithOutputsUpToTheFailure) {
  const fs::path dir = FreshDir("step-limit");
  // 0.02 s takes about 300 steps: the budget runs out a third of the way, after a few outputs.
  const fs::path case_file = WriteRodCase(dir, "limited", 0.02, "", "max_steps = 150");
  const fs::path out = dir / "out";
  const ProgramResult r = RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("shotdyn: error: integration failed at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("budget of 150 steps"), std::string::npos) << r.output;
  // The model-terms diagnosis names a component of the rod.
  EXPECT_NE(r.output.find("likely cause: the step size is limited most by rod.node["), std::string::npos)
      << r.output;
  ExpectIncompleteOutputs(out, "solver_failure", 0.02);
  const auto summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["solver_summary"]["steps"], 150);
}

TEST(ShotdynStopping, ContradictoryConstraintsAreNamedAsTheLikelyCause) {
  const fs::path dir = FreshDir("redundant-pins");
  const fs::path case_file = WriteRodCase(dir, "pinned_twice", 0.02);
  std::ofstream(case_file, std::ios::app) << "\n[[pin]]\nnode = 0\n";  // node 0 is pinned already
  const fs::path out = dir / "out";
  const ProgramResult r = RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("IDA_LSETUP_FAIL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("likely cause: the Newton matrix could not be factored; with constraint pins or spin "
                          "drives this usually means constraints that cannot all be met"),
            std::string::npos)
      << r.output;
  // Failed before the first step: still a complete folder saying so.
  const auto summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["complete"], false);
  EXPECT_EQ(summary["status"], "solver_failure");
  EXPECT_EQ(summary["t_reached_s"], 0.0);
}

TEST(ShotdynStopping, WallClockLimitFromTheCommandLine) {
  const fs::path dir = FreshDir("wall-cli");
  const fs::path case_file = WriteRodCase(dir, "long", 100.0);  // minutes of work without the limit
  const fs::path out = dir / "out";
  const auto start = std::chrono::steady_clock::now();
  const ProgramResult r =
      RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet --wall-clock-limit 0.5");
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("wall-clock limit of 0.5 s was reached at t = "), std::string::npos) << r.output;
  ExpectIncompleteOutputs(out, "wall_clock_limit", 100.0);
  const auto summary = ReadJson(out / "summary.json");
  EXPECT_EQ(summary["inputs"]["solver_options"]["max_wall_time_s"], 0.5);
  EXPECT_GE(summary["timing"]["solver_wall_time_s"].get<double>(), 0.5);
  // Start-up, the step in progress and writing the outputs: well under 5 s even on a
  // loaded 2-core machine, against the minutes the run would take.
  EXPECT_LT(elapsed, 5.5);
}

TEST(ShotdynStopping, WallClockLimitFromTheCase) {
  const fs::path dir = FreshDir("wall-case");
  const fs::path case_file = WriteRodCase(dir, "long", 100.0, "wall_clock_limit = 0.3");
  const fs::path out = dir / "out";
  const ProgramResult r = RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  ExpectIncompleteOutputs(out, "wall_clock_limit", 100.0);
}

TEST(ShotdynStopping, BadWallClockLimitOptionIsBadInput) {
  const fs::path dir = FreshDir("wall-bad");
  for (const char* value : {"0", "-1", "nan", "inf", "abc"}) {
    const fs::path out = dir / "out";
    const ProgramResult r = RunProgram(std::string("run --wall-clock-limit ") + value + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << value << ": " << r.output;
    EXPECT_NE(r.output.find("wall-clock-limit"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << value;
  }
}

class ShotdynSignal : public ::testing::TestWithParam<int> {};

TEST_P(ShotdynSignal, StopsCleanlyWithTheFinishedPartWritten) {
  const int signal_number = GetParam();
  const fs::path dir = FreshDir("signal-" + std::to_string(signal_number));
  // 100 s simulated takes minutes; the wall-clock limit only keeps a broken handler
  // from hanging the test suite (its exit code 4 would then fail the test).
  const fs::path case_file = WriteRodCase(dir, "long", 100.0, "wall_clock_limit = 60");
  const fs::path out = dir / "out";
  BackgroundProgram program({"run", case_file.string(), "-o", out.string()}, dir / "log.txt");
  // Mid-run once the snapshot at t = 5 ms is in the staging folder (a fixed delay is not
  // enough: under AddressSanitizer on a loaded machine set-up alone took over 0.5 s).
  const fs::path staging = fs::path(out.string() + ".partial-" + std::to_string(program.pid()));
  ASSERT_TRUE(WaitFor([&] { return fs::exists(staging / "snapshots" / "snapshot_000.csv"); }, 60s))
      << ReadText(dir / "log.txt");
  ASSERT_FALSE(fs::exists(out)) << "finished before the signal";
  program.Signal(signal_number);
  const int code = program.Wait();
  const std::string log = ReadText(dir / "log.txt");
  EXPECT_EQ(code, 128 + signal_number) << log;
  EXPECT_NE(log.find("interrupted at t = "), std::string::npos) << log;
  EXPECT_NE(log.find(signal_number == SIGINT ? "by SIGINT" : "by SIGTERM"), std::string::npos) << log;
  ExpectIncompleteOutputs(out, "interrupted", 100.0);
  EXPECT_TRUE(fs::exists(out / "snapshots" / "snapshot_000.csv"));  // t = 5 ms was passed
  EXPECT_GE(ReadJson(out / "summary.json")["t_reached_s"].get<double>(), 0.005);
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, ShotdynSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param_info) { return param_info.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace shotdyn::test
