// Sweep files: grid, zip and random expansion, factors against the base case, and
// errors naming the sweep file and key.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"
#include "lib/io/sweep_spec.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

class SweepReader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("shotdyn-sweep-reader-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.toml") << "[run]\nt_end = 0.02\n[[part]]\nname = \"rod\"\nelements = 10\n"
                                         "[part.material]\nE = 2e11\nrho = 7800.0\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SweepSpec Read(const std::string& body) {
    const fs::path p = dir_ / "s.toml";
    std::ofstream(p) << "base = \"base.toml\"\n" << body;
    return ReadSweepFile(p.string());
  }
  std::string ErrorOf(const std::string& body) {
    try {
      (void)Read(body);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  static std::string Values(const SweepSpec& s, size_t p) {
    std::string out;
    for (const auto& r : s.runs) out.append(out.empty() ? "" : " ").append(r.overrides[p].value);
    return out;
  }
  fs::path dir_;
};

TEST_F(SweepReader, GridVariesTheFirstKeySlowest) {
  const SweepSpec s = Read("[[vary]]\nkey = \"run.t_end\"\nvalues = [0.01, 0.02]\n"
                           "[[vary]]\nkey = \"run.solver\"\nvalues = [\"ida-klu\", \"ida-dense\", \"ida-klu\"]\n");
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.combine, "grid");
  EXPECT_EQ(Values(s, 0), "0.01 0.01 0.01 0.02 0.02 0.02");
  EXPECT_EQ(Values(s, 1), "\"ida-klu\" \"ida-dense\" \"ida-klu\" \"ida-klu\" \"ida-dense\" \"ida-klu\"");
  EXPECT_EQ(s.runs[4].index, 4);
  EXPECT_EQ(fs::path(s.base_case), (dir_ / "base.toml").lexically_normal()) << "base is relative to the sweep file";
}

TEST_F(SweepReader, FactorsScaleTheBaseValueAndRoundIntegers) {
  const SweepSpec s = Read("combine = \"zip\"\n[[vary]]\nkey = \"part.rod.material.E\"\nfactors = [0.5, 2]\n"
                           "[[vary]]\nkey = \"part[0].elements\"\nfactors = [0.5, 2.04]\n");
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(Values(s, 0), "1e+11 4e+11");
  EXPECT_EQ(Values(s, 1), "5 20") << "10 x 2.04 = 20.4 rounds to 20 for an integer key";
}

TEST_F(SweepReader, RangesIncludeBothEndsExactly) {
  const SweepSpec s = Read("[[vary]]\nkey = \"run.t_end\"\nrange = {from = 1e-3, to = 1e-1, count = 3, scale = \"log\"}\n");
  // 1e-3, 1e-2, 1e-1: the middle point is exp of the mean log, which is 1e-2 to within rounding.
  ASSERT_EQ(s.runs.size(), 3u);
  EXPECT_EQ(s.runs[0].overrides[0].value, "0.001");
  EXPECT_NEAR(std::stod(s.runs[1].overrides[0].value), 1e-2, 1e-16);
  EXPECT_EQ(s.runs[2].overrides[0].value, "0.1");
  const SweepSpec lin = Read("[[vary]]\nkey = \"part.rod.elements\"\nrange = {from = 4, to = 8, count = 3}\n");
  EXPECT_EQ(Values(lin, 0), "4 6 8");
}

TEST_F(SweepReader, RandomSamplesAreInRangeAndDependOnlyOnTheSeed) {
  const std::string body = "random = {count = 50, seed = 7}\n[[vary]]\nkey = \"part.rod.material.E\"\nmin = 1e11\nmax = 3e11\n"
                           "[[vary]]\nkey = \"run.t_end\"\nmin = 1e-3\nmax = 1e-1\nscale = \"log\"\n";
  const SweepSpec a = Read(body), b = Read(body);
  ASSERT_EQ(a.runs.size(), 50u);
  EXPECT_EQ(Values(a, 0), Values(b, 0));
  EXPECT_EQ(Values(a, 1), Values(b, 1));
  double lo = 1e300, hi = 0;
  for (const auto& r : a.runs) {
    const double e = std::stod(r.overrides[0].value);
    EXPECT_GE(e, 1e11);
    EXPECT_LE(e, 3e11);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  // 50 uniform samples: the chance that all miss the lowest (or highest) fifth is 0.8^50 ≈ 1e-5.
  EXPECT_LT(lo, 1.4e11);
  EXPECT_GT(hi, 2.6e11);
  const SweepSpec c = Read("random = {count = 50, seed = 8}\n[[vary]]\nkey = \"run.t_end\"\nmin = 1\nmax = 2\n");
  EXPECT_NE(Values(a, 1), Values(c, 0));
}

TEST(ShippedSweeps, TheStiffnessSweepOfTheDefaultRoundIsTwoHundredValidRuns) {
  // cases/sweeps/apfsds_stiffness_200.toml (docs/workflows.md "Measured"): its base case and
  // every one of its 200 variants must read, or the documented command breaks silently.
  const SweepSpec s = ReadSweepFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/sweeps/apfsds_stiffness_200.toml");
  ASSERT_EQ(s.runs.size(), 200u);
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[0].key, "part.penetrator.material.E");
  EXPECT_EQ(s.parameters[1].key, "band.front.clearance");
  EXPECT_EQ(std::stod(s.runs.back().overrides[1].value), 4e-4) << "the clearance range ends exactly on 0.4 mm";
  for (const SweepRun& run : s.runs) EXPECT_NO_THROW((void)ReadCaseFile(s.base_case, {"ida-klu"}, run.overrides)) << run.index;
}

TEST_F(SweepReader, SetFixesKeysForEveryRunBeforeTheSweptValues) {
  const SweepSpec s = Read("set = [\"run.t_end=0.05\", \"part[0].elements=4\"]\n"
                           "[[vary]]\nkey = \"part.rod.material.E\"\nfactors = [0.5]\n");
  ASSERT_EQ(s.fixed_overrides.size(), 2u);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(Values(s, 0), "1e+11") << "the swept key alone is the run's own override";
  const std::vector<CaseOverride> all = OverridesWithSet(s, s.runs[0].overrides);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].Text(), "part[0].elements=4");
  EXPECT_EQ(all[2].Text(), "part.rod.material.E=1e+11");
  const std::string text = ApplyOverridesToText("[run]\nt_end = 0.02\n[[part]]\nname = \"rod\"\nelements = 10\n", "base", all);
  EXPECT_NE(text.find("t_end = 0.05"), std::string::npos) << text;
  EXPECT_NE(text.find("elements = 4"), std::string::npos) << text;
}

TEST_F(SweepReader, ErrorsNameTheSweepKey) {
  EXPECT_NE(ErrorOf("set = \"run.t_end=1\"\n[[vary]]\nkey = \"run.t_end\"\nvalues = [1]\n").find("key 'set'"), std::string::npos);
  EXPECT_NE(ErrorOf("set = [\"run.t_end\"]\n[[vary]]\nkey = \"run.solver\"\nvalues = [1]\n").find("set[0]"), std::string::npos);
  EXPECT_NE(ErrorOf("set = [\"run.t_end=1\"]\n[[vary]]\nkey = \"run.t_end\"\nvalues = [1]\n").find("both varied and fixed"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[[vary]]\nkey = \"run.t_end\"\n").find("vary[0]"), std::string::npos);
  EXPECT_NE(ErrorOf("[[vary]]\nkey = \"part.shaft.elements\"\nvalues = [1]\n").find("vary[0].key"), std::string::npos);
  EXPECT_NE(ErrorOf("[[vary]]\nkey = \"run.solver\"\nfactors = [1]\n").find("factors need a number"), std::string::npos);
  EXPECT_NE(ErrorOf("combine = \"zip\"\n[[vary]]\nkey = \"run.t_end\"\nvalues = [1, 2]\n[[vary]]\nkey = \"part.rod.elements\"\nvalues = [1]\n")
                .find("same number of values"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[[vary]]\nkey = \"run.t_end\"\nmin = 1\nmax = 2\n").find("[random]"), std::string::npos);
  EXPECT_NE(ErrorOf("bogus = 1\n[[vary]]\nkey = \"run.t_end\"\nvalues = [1]\n").find("'bogus'"), std::string::npos);
  EXPECT_NE(ErrorOf("[[vary]]\nkey = \"run.t_end\"\nvalues = [1]\n[[vary]]\nkey = \"run.t_end\"\nvalues = [2]\n").find("twice"),
            std::string::npos);
}

}  // namespace
}  // namespace shotdyn
