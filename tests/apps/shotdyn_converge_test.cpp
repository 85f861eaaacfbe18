// `shotdyn converge` through the real program: bad input is refused naming the option or
// key with nothing written; a small study writes converge.csv and summary.json whose
// numbers are the runs' own launch values and follow Roache's formulas. Runs use the
// rifled 30 mm round (12 elements, about 0.6 s a run) at factor 1.5.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

bool HaveMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") == 0; }

const std::string kRifled = std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml";

TEST(Converge, BadInputIsExit2NamingTheOptionOrKeyAndWritesNothing) {
  const fs::path dir = FreshDir("converge-bad");
  const fs::path rod = WriteRodCase(dir, "rod", 0.01);  // no [bore]
  const struct {
    std::string args, named;
  } cases[] = {
      {kRifled + " --levels 2", "--levels"},
      {kRifled + " --factor 1.1", "--factor"},
      {rod.string(), "bore"},
      {kRifled + " --set part.projectile.material.EE=1", "part.projectile.material.EE"},
      {kRifled + " --set part.nonesuch.elements=3", "nonesuch"},
      {kRifled + " --solver nonesuch", "run.solver"},
      {kRifled + " --ensemble 3", "--ensemble"},
      {kRifled + " --perturb band.bourrelet.clearance=0.1", "--perturb"},
      {kRifled + " --ensemble 2 --perturb part.projectile.elements=0.1", "part.projectile.elements"},
      {kRifled + " --ensemble 2 --perturb 'band.bourrelet.offset[1]=0.1'", "band.bourrelet.offset[1]"},
      {kRifled + " --ensemble 2 --perturb band.bourrelet.clearance=2", "--perturb"},
      {kRifled + " --ensemble 2 --perturb band.nonesuch.clearance=0.1", "nonesuch"},
      {kRifled + " --ensemble 2 --perturb band.bourrelet.clearance=0.1 --perturb band.bourrelet.clearance=0.2", "twice"},
  };
  for (const auto& c : cases) {
    const fs::path out = AbsentDir("converge-bad-out");
    const ProgramResult r = RunProgram("converge " + c.args + " -q -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << "names " << c.named << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args << ": nothing is written";
  }
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

TEST(Converge, StudyOfTheRifledRoundFollowsTheRunsAndRoachesFormulas) {
  const fs::path out = AbsentDir("converge");
  const ProgramResult r = RunProgram("converge " + kRifled +
                                    " --set part.projectile.elements=12 --set solver.rtol=1e-5"  // the coarse mesh: fast
                                    " --levels 3 --factor 1.5 -j 2 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pitch_rate_rad_s"), std::string::npos) << "the report table: " << r.output;

  // Level k has 12 × 1.5^k elements (12, 18, 27) and the tolerance run the finest mesh.
  for (const auto& [name, elements] : std::vector<std::pair<std::string, int>>{
           {"level_0", 12}, {"level_1", 18}, {"level_2", 27}, {"tolerance", 27}}) {
    const auto run = ReadJson(out / name / "summary.json");
    EXPECT_EQ(run["inputs"]["parts"][0]["elements"].get<int>(), elements) << name;
    EXPECT_TRUE(run["complete"].get<bool>()) << name;
  }
  const auto fine = ReadJson(out / "level_2" / "summary.json");
  const auto tol = ReadJson(out / "tolerance" / "summary.json");
  EXPECT_DOUBLE_EQ(tol["inputs"]["solver_options"]["rtol"].get<double>(),
                   fine["inputs"]["solver_options"]["rtol"].get<double>() / 100);
  EXPECT_DOUBLE_EQ(tol["inputs"]["solver_options"]["atol_position_m"].get<double>(),
                   fine["inputs"]["solver_options"]["atol_position_m"].get<double>() / 100);

  const auto csv = ReadCsv(out / "converge.csv");
  ASSERT_EQ(csv.size(), 5u) << "header, 3 levels, the tolerance run";
  const auto& header = csv[0];
  auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("elements_projectile"), header.size());
  ASSERT_LT(col("pitch_rate_rad_s"), header.size());
  ASSERT_LT(col("steps"), header.size());
  ASSERT_LT(col("wall_time_s"), header.size());
  EXPECT_EQ(csv[3][col("elements_projectile")], "27");
  EXPECT_EQ(csv[4][col("run")], "tolerance");
  EXPECT_DOUBLE_EQ(std::stod(csv[2][col("h")]), 12.0 / 18.0);
  // The CSV's launch values are the runs' own.
  EXPECT_DOUBLE_EQ(std::stod(csv[3][col("pitch_rate_rad_s")]),
                   fine["launch"]["at_exit"]["pitch_rate_rad_s"].get<double>());

  const auto doc = ReadJson(out / "summary.json");
  EXPECT_TRUE(doc["complete"].get<bool>());
  for (const std::string name : {"pitch_rate_rad_s", "yaw_rate_rad_s", "bounce_velocity_z_m_s", "spin_rate_rad_s",
                                 "axial_velocity_m_s"}) {
    const auto& p = doc["parameters"][name];
    ASSERT_TRUE(p.is_object()) << name;
    const auto v = p["values"].get<std::vector<double>>();  // coarse to fine
    ASSERT_EQ(v.size(), 3u);
    EXPECT_GT(p["scale"].get<double>(), 0) << name;
    const std::string kind = p["kind"].get<std::string>();
    const double e21 = v[1] - v[2], e32 = v[0] - v[1];
    if (kind == "monotone") {
      // Roache with r = 1.5 (no count rounded: 12, 18, 27): p = ln(e32/e21) / ln 1.5, and the
      // Richardson value and GCI from it; 1e-9 relative: the program's bisection-free
      // constant-ratio branch agrees with this to round-off.
      const double order = std::log(e32 / e21) / std::log(1.5);
      EXPECT_NEAR(p["order"].get<double>(), order, 1e-9 * std::abs(order)) << name;
      const double rp1 = std::pow(1.5, order) - 1;
      EXPECT_NEAR(p["richardson"].get<double>(), v[2] - e21 / rp1, 1e-9 * std::abs(v[2]) + 1e-15) << name;
      EXPECT_NEAR(p["gci_fine"].get<double>(), 1.25 * std::abs(e21 / p["scale"].get<double>()) / rp1, 1e-9) << name;
    } else {
      EXPECT_TRUE(p["order"].is_null()) << name << " is " << kind << ": no order is invented";
      if (kind == "oscillatory") {
        EXPECT_LT(e21 * e32, 0) << name;
      }
    }
    EXPECT_DOUBLE_EQ(p["tolerance_difference"].get<double>(),
                     std::abs(tol["launch"]["at_exit"][name].get<double>() - v[2]))
        << name;
  }

  if (HaveMatplotlib()) {  // `shotdyn plot` recognises the folder
    const ProgramResult plot = RunProgram("plot " + out.string());
    ASSERT_EQ(plot.exit_code, 0) << plot.output;
    EXPECT_GT(fs::file_size(out / "plots" / "convergence.png"), 1000u) << plot.output;
  }
}

TEST(Converge, RefinesTheBarrelWithTheShotAndJudgesTheMuzzleByPairs) {
  // The tank gun on coarse meshes (about 0.5 s a run): the barrel's elements are refined by
  // the same factor as the shot's parts, and the muzzle's motion at exit is analysed.
  const fs::path out = AbsentDir("converge-barrel");
  const ProgramResult r = RunProgram("converge " + std::string(SHOTDYN_SOURCE_DIR) + "/cases/tank_gun_120mm.toml" +
                                     " --set part.penetrator.elements=12 --set part.sabot.elements=4"
                                     " --set barrel.elements=8 --set solver.rtol=1e-5"
                                     " --levels 3 --factor 1.5 -j 2 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 8 × 1.5^k = 8, 12, 18 barrel elements, the tolerance run at the finest.
  for (const auto& [name, elements] : std::vector<std::pair<std::string, int>>{
           {"level_0", 8}, {"level_1", 12}, {"level_2", 18}, {"tolerance", 18}})
    EXPECT_EQ(ReadJson(out / name / "summary.json")["inputs"]["barrel"]["elements"].get<int>(), elements) << name;
  const auto csv = ReadCsv(out / "converge.csv");
  const auto& header = csv[0];
  const size_t col = static_cast<size_t>(std::find(header.begin(), header.end(), "elements_barrel") - header.begin());
  ASSERT_LT(col, header.size());
  EXPECT_EQ(csv[2][col], "12");
  const auto doc = ReadJson(out / "summary.json");
  EXPECT_EQ(doc["elements"]["barrel"].get<std::vector<int>>(), (std::vector<int>{8, 12, 18}));
  const auto fine = ReadJson(out / "level_2" / "summary.json")["launch"]["at_exit"]["barrel"];
  const auto& z = doc["parameters"]["barrel.muzzle_z_m"];
  ASSERT_TRUE(z.is_object()) << doc["parameters"].dump();
  EXPECT_EQ(z["scale_basis"].get<std::string>(), "max(|muzzle y|, |muzzle z|) at the finest mesh");
  EXPECT_DOUBLE_EQ(z["scale"].get<double>(), std::max(std::abs(fine["muzzle_y_m"].get<double>()),
                                                      std::abs(fine["muzzle_z_m"].get<double>())));
}

TEST(Converge, StoppedBySigtermExits143AndLeavesNothing) {
  const fs::path parent = FreshDir("converge-stop");
  const fs::path out = parent / "study";
  BackgroundProgram program({"converge", kRifled, "--factor", "1.5", "-j", "2", "-q", "-o", out.string()},
                            parent / "log.txt");
  // Once the children are running (their staging folders exist inside the study's own).
  auto children_started = [&] {
    for (const auto& e : fs::directory_iterator(parent))
      if (e.path().filename().string().rfind("study.partial-", 0) == 0 && fs::exists(e.path() / "logs") &&
          !fs::is_empty(e.path() / "logs"))
        return true;
    return false;
  };
  ASSERT_TRUE(WaitFor(children_started, std::chrono::seconds(30))) << ReadText(parent / "log.txt");
  program.Signal(SIGTERM);
  EXPECT_EQ(program.Wait(), 143) << ReadText(parent / "log.txt");
  EXPECT_FALSE(fs::exists(out)) << "nothing is written";
  for (const auto& e : fs::directory_iterator(parent))
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << "staging removed: " << e.path();
}

TEST(Converge, EnsembleAnalysesTheMembersMeanWithTheSameDrawsAtEveryLevel) {
  // 6 elements at factor 1.5: 6, 9, 14 (13.5 rounded), so unequal ratios; two members.
  const fs::path out = AbsentDir("converge-ensemble");
  const ProgramResult r = RunProgram("converge " + kRifled + " --set part.projectile.elements=6 --set solver.rtol=1e-5 --factor 1.5 -j 2 -q" +
                                     " --ensemble 2 --perturb band.bourrelet.clearance=0.05 -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto doc = ReadJson(out / "summary.json");
  EXPECT_EQ(doc["ensemble"]["members"].get<int>(), 2);
  EXPECT_EQ(doc["elements"]["projectile"].get<std::vector<int>>(), (std::vector<int>{6, 9, 14}));
  // Member m has one clearance, the same at every level and in its tolerance run, within ±5 %.
  std::vector<double> clearance;
  for (int m = 0; m < 2; ++m) {
    const std::string suffix = "_m00" + std::to_string(m);
    double c = 0;
    for (const std::string level : {"level_0", "level_1", "level_2", "tolerance"}) {
      const auto run = ReadJson(out / (level + suffix) / "summary.json");
      const std::string copy = ReadText(out / (level + suffix) / "case.toml");
      const size_t at = copy.find("band.bourrelet.clearance=");
      ASSERT_NE(at, std::string::npos) << level << suffix;
      const double value = std::stod(copy.substr(at + 25));
      if (level != "level_0") {
        EXPECT_EQ(value, c) << level << suffix << ": the same draw at every level";
      }
      c = value;
    }
    EXPECT_NEAR(c, 1e-4, 0.05 * 1e-4 + 1e-18) << "within ±5 % of the case's 0.1 mm";
    clearance.push_back(c);
  }
  EXPECT_NE(clearance[0], clearance[1]) << "the members differ";
  // The analysed values are the members' mean; the spread their standard deviation.
  const auto& p = doc["parameters"]["pitch_rate_rad_s"];
  for (int k = 0; k < 3; ++k) {
    const std::string level = "level_" + std::to_string(k);
    const double a = ReadJson(out / (level + "_m000") / "summary.json")["launch"]["at_exit"]["pitch_rate_rad_s"].get<double>();
    const double b = ReadJson(out / (level + "_m001") / "summary.json")["launch"]["at_exit"]["pitch_rate_rad_s"].get<double>();
    // 1e-12: a mean and a two-point standard deviation differ only by round-off from these.
    EXPECT_NEAR(p["values"][k].get<double>(), 0.5 * (a + b), 1e-12 * (std::abs(a) + std::abs(b)));
    EXPECT_NEAR(p["spread"][k].get<double>(), std::abs(a - b) / std::sqrt(2.0), 1e-9 * std::abs(a - b) + 1e-15);
  }
}

}  // namespace
}  // namespace shotdyn
