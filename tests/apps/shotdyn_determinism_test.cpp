// Determinism: the real program run twice on the same case writes bit-identical
// history.csv, snapshots and case copy, and a summary.json that differs only in its
// "timing" object (the one place wall-clock measurements are kept).

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

/// Every regular file under `dir`, as paths relative to it, sorted.
std::vector<fs::path> FilesUnder(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShotdynDeterminism, TwoRunsOfOneCaseWriteIdenticalOutputs) {
  const fs::path dir = FreshDir("determinism");
  // Long enough for a few hundred steps with order and step-size changes, KLU refactorisations
  // and both snapshots; the spin makes every component of the state move.
  const fs::path case_file = WriteRodCase(dir, "rod", 0.05);
  const fs::path first = dir / "first";
  const fs::path second = dir / "second";
  for (const fs::path& out : {first, second}) {
    const ProgramResult r = RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }

  const std::vector<fs::path> files = FilesUnder(first);
  ASSERT_EQ(files, FilesUnder(second));
  for (const char* expected : {"history.csv", "summary.json", "case.toml", "snapshots/snapshot_000.csv",
                               "snapshots/snapshot_001.csv"})
    EXPECT_NE(std::find(files.begin(), files.end(), fs::path(expected)), files.end()) << expected;

  for (const fs::path& file : files) {
    if (file == "summary.json") continue;
    const std::string a = ReadText(first / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == ReadText(second / file)) << file << " differs between two runs of the same case";
  }

  nlohmann::json a = ReadJson(first / "summary.json");
  nlohmann::json b = ReadJson(second / "summary.json");
  ASSERT_TRUE(a.contains("timing") && b.contains("timing"));
  EXPECT_GT(a["solver_summary"]["steps"].get<long>(), 100);  // a real integration was compared
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a, b) << "summary.json differs outside \"timing\":\n" << nlohmann::json::diff(a, b).dump(1);
}

}  // namespace
}  // namespace shotdyn::test
