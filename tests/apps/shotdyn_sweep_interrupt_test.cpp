// `shotdyn sweep` stopped by SIGINT (Ctrl-C) or SIGTERM (kill, a batch system) part-way:
// the running runs stop cleanly, sweep.csv still lists every run with its status, the exit
// code is 128 + signal, and the same command then resumes the sweep, keeping the complete
// runs and finishing the rest.

#include <signal.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

// Eight variants of the rifled 30 mm round on a coarse mesh (24 elements, rtol 1e-6: about
// 0.2 s each in a release build, against the 20 ms at which the test polls; the shipped 96 at
// 1e-8 take minutes each under the sanitizers), run one at a time so that a signal sent after
// the first completes lands mid-sweep.
fs::path WriteSweep(const fs::path& dir) {
  const fs::path file = dir / "sweep.toml";
  std::ofstream(file) << "base = \"" << SHOTDYN_TEST_DATA_DIR << "/../../cases/rifled_30mm.toml\"\n"
                      << "set = [\"part.projectile.elements=24\"]\n"
                      << "[[vary]]\nkey = \"solver.rtol\"\nvalues = [1e-6]\n"
                      << "[[vary]]\nkey = \"part.projectile.material.E\"\n"
                      << "factors = [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5]\n";
  return file;
}

// run index → (status, the rest of its row).
std::map<std::string, std::pair<std::string, std::string>> Rows(const fs::path& csv) {
  std::map<std::string, std::pair<std::string, std::string>> rows;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    rows[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
  }
  return rows;
}

bool Complete(const fs::path& run_dir) {
  std::ifstream in(run_dir / "summary.json");
  if (!in) return false;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.find("\"complete\": true") != std::string::npos;
}

class SweepInterrupt : public ::testing::TestWithParam<int> {};

TEST_P(SweepInterrupt, WritesEveryRunsStatusAndTheSameCommandResumes) {
  const int signal_number = GetParam();
  const fs::path dir = FreshDir(std::string("sweep-interrupt-") + std::to_string(signal_number));
  const fs::path sweep = WriteSweep(dir), out = dir / "out";
  const std::vector<std::string> args = {"sweep", sweep.string(), "-j", "1", "-o", out.string()};
  {
    BackgroundProgram program(args, dir / "first.log");
    ASSERT_TRUE(WaitFor([&] { return Complete(out / "run_0000"); }, std::chrono::seconds(120)))
        << "the first run did not complete";
    program.Signal(signal_number);
    EXPECT_EQ(program.Wait(), 128 + signal_number) << "exit code 128 + signal";
  }
  ASSERT_TRUE(fs::exists(out / "sweep.csv")) << "an interrupted sweep still writes sweep.csv";
  EXPECT_FALSE(fs::exists(out / "sweep.csv.partial"));
  const auto first = Rows(out / "sweep.csv");
  ASSERT_EQ(first.size(), 8u) << "one row per run, whether it ran or not";
  int ok = 0, stopped = 0;
  for (const auto& [run, row] : first) {
    EXPECT_TRUE(row.first == "ok" || row.first == "interrupted" || row.first == "not run")
        << "run " << run << ": " << row.first << " " << row.second;
    ok += row.first == "ok";
    stopped += row.first != "ok";
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(stopped, 1) << "the signal came after the first of eight runs; some must be left";
  std::ifstream log(dir / "first.log");
  const std::string first_log((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(first_log.find("resume"), std::string::npos) << first_log;

  // The same command again: the complete runs are kept as they were, the others run.
  const ProgramResult again = RunProgram("sweep " + sweep.string() + " -j 1 -q -o " + out.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find(std::to_string(ok) + " resumed"), std::string::npos) << again.output;
  const auto second = Rows(out / "sweep.csv");
  ASSERT_EQ(second.size(), 8u);
  for (const auto& [run, row] : second) {
    EXPECT_EQ(row.first, "ok") << "run " << run << ": " << row.second;
    if (first.at(run).first == "ok") {
      EXPECT_EQ(row.second, first.at(run).second) << "run " << run << " kept";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BySignal, SweepInterrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& p) { return p.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace shotdyn::test
