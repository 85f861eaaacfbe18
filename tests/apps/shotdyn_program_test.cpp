// Runs the real shotdyn program: every bad case file of the corpus gives exit
// code 2, one clear message naming the file and the key, and writes nothing; a
// good short case writes its outputs and exits 0; bad command lines exit 2.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

std::string FirstLineExpectation(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("# expect:", 0) == 0) {
      std::string e = line.substr(9);
      while (!e.empty() && e.front() == ' ') e.erase(e.begin());
      return e;
    }
  return {};
}

class BadCase : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCase, ExitsTwoWithAClearMessageAndWritesNothing) {
  const fs::path file = GetParam();
  const fs::path out = AbsentDir(file.stem().string());
  const ProgramResult r = RunProgram("run " + file.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.filename().string()), std::string::npos) << "message does not name the file: " << r.output;
  const std::string expect = FirstLineExpectation(file);
  ASSERT_FALSE(expect.empty()) << "corpus file lacks '# expect:'";
  EXPECT_NE(r.output.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.output;
  EXPECT_FALSE(fs::exists(out)) << "bad input must write nothing";
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one message line: " << r.output;
}

std::vector<std::string> CorpusFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(SHOTDYN_TEST_DATA_DIR) / "cases" / "bad"))
    if (e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCase, ::testing::ValuesIn(CorpusFiles()), [](const auto& param_info) {
  std::string s = fs::path(param_info.param).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
});

TEST(ShotdynProgram, MissingCaseFileIsBadInput) {
  const fs::path out = AbsentDir("missing");
  const ProgramResult r = RunProgram("run /nonexistent/case.toml -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/case.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ShotdynProgram, UnknownSolverOptionIsBadInput) {
  const fs::path out = AbsentDir("solver");
  const ProgramResult r = RunProgram("run --solver rk99 -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("rk99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ida-klu"), std::string::npos) << "should list the accepted solvers: " << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ShotdynProgram, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(RunProgram("fly").exit_code, 2);
  EXPECT_EQ(RunProgram("run --no-such-flag").exit_code, 2);
}

TEST(ShotdynProgram, ShortRunWritesAllOutputs) {
  const fs::path dir = FreshDir("good");
  const fs::path case_file = WriteRodCase(dir, "short", 0.02);
  const fs::path out = dir / "out";
  const ProgramResult r = RunProgram("run " + case_file.string() + " -o " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(out.string()), std::string::npos) << "must say where the outputs went: " << r.output;
  for (const char* f : {"summary.json", "history.csv", "case.toml", "snapshots/snapshot_000.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream hist(out / "history.csv");
  std::string header;
  std::getline(hist, header);
  EXPECT_EQ(header.rfind("t,spin_angle_rad,spin_rate_rad_s", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(hist, line);) ++rows;
  EXPECT_EQ(rows, 21);  // t = 0 and 20 outputs at 1 ms
  const std::string summary = ReadText(out / "summary.json");
  EXPECT_NE(summary.find("\"complete\": true"), std::string::npos);
  EXPECT_NE(summary.find("\"steps\""), std::string::npos);
  // Leaves no staging folder beside the output.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

// `shotdyn run` with no case fires the built-in APFSDS round to shot exit and reports its
// launch parameters; the exit values follow the paper's definitions (tested in
// tests/models/launch_parameters_test.cpp), here only that the run gets there.
TEST(ShotdynProgram, DefaultRunFiresTheRoundAndPrintsLaunchParameters) {
  const fs::path dir = FreshDir("default");
  const ProgramResult r = RunProgram("run -o " + (dir / "out").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"shot exit at t =", "pitch rate", "yaw rate", "bounce vel y", "bend"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << " missing from: " << r.output;
  const std::string summary = ReadText(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"shot_exited\": true"), std::string::npos);
  EXPECT_NE(summary.find("\"pitch_rate_rad_s\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "launch.csv"));
}

}  // namespace
}  // namespace shotdyn::test
