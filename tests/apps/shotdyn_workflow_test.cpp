// Research workflows through the real program: `run --set`, `sweep`, `info`, `plot`.
// Runs use the rifled 30 mm round (about 0.6 s each), shortened where the test
// only needs a complete run.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

Result Shotdyn(const std::string& args) {
  const std::string cmd = std::string(SHOTDYN_PROGRAM) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("shotdyn-workflow-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kRifled = std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml";

TEST(RunSet, OverridesReachTheModelAndTheCaseCopy) {
  const fs::path out = TempDir("set");
  const Result r = Shotdyn("run " + kRifled + " -q -o " + out.string() +
                       " --set part.projectile.material.E=1.9e11 --set 'run.solver=\"ida-dense\"'"
                       " --set part[0].elements=8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto doc = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(doc["inputs"]["parts"][0]["E_pa"].get<double>(), 1.9e11);
  EXPECT_EQ(doc["inputs"]["parts"][0]["elements"].get<int>(), 8);
  EXPECT_EQ(doc["solver_summary"]["solver"].get<std::string>(), "ida-dense");
  const std::string copy = ReadText(out / "case.toml");
  EXPECT_NE(copy.find("part.projectile.material.E=1.9e11"), std::string::npos) << "the copy records the overrides";
  // The copy is the case as run: running it again without overrides reads the same inputs.
  const fs::path again = TempDir("set-again");
  ASSERT_EQ(Shotdyn("run " + (out / "case.toml").string() + " -q -o " + again.string()).exit_code, 0);
  const auto doc2 = nlohmann::json::parse(ReadText(again / "summary.json"));
  EXPECT_EQ(doc2["inputs"]["parts"], doc["inputs"]["parts"]);
}

TEST(RunSet, BadOverrideIsBadInputNamingItAndWritesNothing) {
  for (const std::string o : {"band.rear.clearance=1", "part.projectile.material.E=-5", "part[0].material.E", "x..y=1"}) {
    const fs::path out = TempDir("set-bad");
    const Result r = Shotdyn("run " + kRifled + " -o " + out.string() + " --set '" + o + "'");
    EXPECT_EQ(r.exit_code, 2) << o << ": " << r.output;
    EXPECT_NE(r.output.find("'" + o + "'"), std::string::npos) << "message names the override: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << o;
  }
}

}  // namespace
