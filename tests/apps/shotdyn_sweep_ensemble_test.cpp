// `shotdyn sweep --ensemble M --perturb KEY=REL` through the real program (issue 11 item 6):
// bad ensemble options are refused naming the option or key with nothing written; an
// ensemble sweep runs every variant M times with member m's same draws in every variant,
// each key perturbed about the variant's own value, and ensemble.csv holds the mean and
// spread of the members' own summary.json values. Runs use the rifled 30 mm round at
// 6 elements and rtol 1e-5 (about 0.3 s a run): the statistics, not the physics, are tested.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

// Two variants (E × 1 and × 1.02) of the coarse rifled round.
fs::path WriteSweep(const fs::path& dir) {
  const fs::path file = dir / "s.toml";
  std::ofstream(file) << "base = \"" << SHOTDYN_SOURCE_DIR << "/cases/rifled_30mm.toml\"\n"
                      << R"(combine = "zip"
[[vary]]
key = "part.projectile.elements"
values = [6, 6]
[[vary]]
key = "solver.rtol"
values = [1e-5, 1e-5]
[[vary]]
key = "part.projectile.material.E"
factors = [1.0, 1.02]
)";
  return file;
}

// Rows of a CSV without quoted fields, as maps from the header's names.
std::vector<std::map<std::string, std::string>> ReadCsvRows(const fs::path& file) {
  std::ifstream in(file);
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(SweepEnsemble, BadOptionsAreExit2NamingTheOptionOrKeyAndWriteNothing) {
  const fs::path dir = FreshDir("sweep-ensemble-bad");
  const std::string sweep = WriteSweep(dir).string();
  const struct {
    std::string args, named;
  } cases[] = {
      {"--ensemble 3", "--ensemble"},                                            // members without perturbations
      {"--ensemble 0 --perturb band.bourrelet.clearance=0.1", "--ensemble"},
      {"--perturb band.bourrelet.clearance=0.1", "--perturb"},                   // perturbations without members
      {"--ensemble 2 --perturb part.projectile.elements=0.1", "part.projectile.elements"},  // an integer
      {"--ensemble 2 --perturb 'band.bourrelet.offset[1]=0.1'", "band.bourrelet.offset[1]"},  // 0 in the case
      {"--ensemble 2 --perturb band.bourrelet.clearance=2", "--perturb"},        // not small
      {"--ensemble 2 --perturb band.bourrelet.clearance=x", "--perturb"},
      {"--ensemble 2 --perturb band.nonesuch.clearance=0.1", "nonesuch"},
      {"--ensemble 2 --perturb band.bourrelet.clearance=0.1 --perturb band.bourrelet.clearance=0.2", "twice"},
  };
  for (const auto& c : cases) {
    const fs::path out = AbsentDir("sweep-ensemble-bad-out");
    const ProgramResult r = RunProgram("sweep " + sweep + " " + c.args + " -q -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << "names " << c.named << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args << ": nothing is written";
  }
}

TEST(SweepEnsemble, MembersShareTheirDrawsAcrossVariantsAndTheStatisticsAreTheMembers) {
  const fs::path dir = FreshDir("sweep-ensemble");
  const fs::path out = dir / "out";
  const int members = 3;
  const ProgramResult r =
      RunProgram("sweep " + WriteSweep(dir).string() + " --ensemble 3 --perturb band.bourrelet.clearance=0.05" +
                 " --perturb part.projectile.material.E=0.01 -j 2 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pitch rate"), std::string::npos) << "the report: " << r.output;

  const auto rows = ReadCsvRows(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u * members) << "a row per variant and member";
  std::map<std::pair<int, int>, std::map<std::string, std::string>> by;  // (run, member)
  for (const auto& row : rows) by[{std::stoi(row.at("run")), std::stoi(row.at("member"))}] = row;
  // One schema: every result column is read from the run's summary.json, so a complete run
  // fills each of them (a pointer the run does not write would leave its column empty).
  for (const auto& row : rows)
    for (const auto& [column, value] : row)
      if (column != "error") {
        EXPECT_FALSE(value.empty()) << column << " of run " << row.at("run") << " member " << row.at("member");
      }
  const double e_case = 205e9;
  for (int m = 0; m < members; ++m) {
    const auto& a = by.at({0, m});
    const auto& b = by.at({1, m});
    EXPECT_EQ(a.at("status"), "ok");
    // The same clearance in both variants (common random numbers), within ±5 % of 0.1 mm.
    const double c = std::stod(a.at("band.bourrelet.clearance"));
    EXPECT_EQ(std::stod(b.at("band.bourrelet.clearance")), c) << "member " << m;
    EXPECT_NEAR(c, 1e-4, 0.05e-4 * (1 + 1e-12)) << "member " << m;
    // E perturbed about each variant's own value with the same draw: the ratio is the swept 1.02
    // (1e-12: the two products and their text round-trip differ by round-off only).
    const double ea = std::stod(a.at("part.projectile.material.E"));
    const double eb = std::stod(b.at("part.projectile.material.E"));
    EXPECT_NEAR(eb / ea, 1.02, 1e-12) << "member " << m;
    EXPECT_NEAR(ea, e_case, 0.01 * e_case * (1 + 1e-12)) << "member " << m;
    if (m > 0) {
      EXPECT_NE(c, std::stod(by.at({0, 0}).at("band.bourrelet.clearance"))) << "members differ";
    }
  }

  // ensemble.csv: the mean and sample standard deviation of the members' own summary.json.
  const auto stats = ReadCsvRows(out / "ensemble.csv");
  ASSERT_EQ(stats.size(), 2u);
  for (int run = 0; run < 2; ++run) {
    EXPECT_EQ(stats[static_cast<size_t>(run)].at("complete"), std::to_string(members));
    for (const std::string q : {"pitch_rate_rad_s", "yaw_rate_rad_s", "axial_velocity_m_s"}) {
      std::vector<double> v;
      char name[32];
      for (int m = 0; m < members; ++m) {
        std::snprintf(name, sizeof name, "run_%04d_m%03d", run, m);
        v.push_back(ReadJson(out / name / "summary.json")["launch"]["at_exit"][q].get<double>());
      }
      const double mean = (v[0] + v[1] + v[2]) / 3;
      const double sd = std::sqrt(((v[0] - mean) * (v[0] - mean) + (v[1] - mean) * (v[1] - mean) +
                                   (v[2] - mean) * (v[2] - mean)) / 2);
      const auto& s = stats[static_cast<size_t>(run)];
      // 1e-12 relative: a mean and standard deviation of three numbers differ by round-off only.
      EXPECT_NEAR(std::stod(s.at(q + "_mean")), mean, 1e-12 * std::abs(mean)) << q;
      EXPECT_NEAR(std::stod(s.at(q + "_spread")), sd, 1e-9 * sd + 1e-15) << q;
      EXPECT_NEAR(std::stod(s.at(q + "_standard_error")), sd / std::sqrt(3.0), 1e-9 * sd + 1e-15) << q;
      EXPECT_GT(sd, 0) << q << ": the perturbations move it";
    }
  }

  // `plot` reads the ensemble's sweep.csv: the swept key and each perturbed key as keys.
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0) return;
  const ProgramResult p = RunProgram("plot " + out.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const std::string key : {"part.projectile.material.E", "band.bourrelet.clearance"})
    EXPECT_TRUE(fs::exists(out / "plots" / ("sensitivity_" + key + ".png"))) << key << ": " << p.output;
}

}  // namespace
}  // namespace shotdyn::test
