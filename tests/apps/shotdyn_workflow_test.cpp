// Research workflows through the real program: `run --set`, `sweep`, `info`, `plot`.
// Runs use the rifled 30 mm round (about 0.6 s each), shortened where the test
// only needs a complete run.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

bool HaveMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") == 0; }

const std::string kRifled = std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml";
// Its mesh and tolerance coarsened where a test needs a complete run, not converged values
// (the shipped 96 elements at rtol 1e-8 take minutes under the sanitizers).
const std::string kCoarse = " --set part.projectile.elements=12 --set solver.rtol=1e-5";

TEST(RunSet, OverridesReachTheModelAndTheCaseCopy) {
  const fs::path out = AbsentDir("set");
  const ProgramResult r = RunProgram("run " + kRifled + " -q -o " + out.string() +
                                     " --set part.projectile.material.E=1.9e11 --set 'run.solver=\"ida-dense\"'"
                                     " --set part[0].elements=8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto doc = ReadJson(out / "summary.json");
  EXPECT_EQ(doc["inputs"]["parts"][0]["E_pa"].get<double>(), 1.9e11);
  EXPECT_EQ(doc["inputs"]["parts"][0]["elements"].get<int>(), 8);
  EXPECT_EQ(doc["solver_summary"]["solver"].get<std::string>(), "ida-dense");
  const std::string copy = ReadText(out / "case.toml");
  EXPECT_NE(copy.find("part.projectile.material.E=1.9e11"), std::string::npos) << "the copy records the overrides";
  // The copy is the case as run: running it again without overrides reads the same inputs.
  const fs::path again = AbsentDir("set-again");
  ASSERT_EQ(RunProgram("run " + (out / "case.toml").string() + " -q -o " + again.string()).exit_code, 0);
  const auto doc2 = ReadJson(again / "summary.json");
  EXPECT_EQ(doc2["inputs"]["parts"], doc["inputs"]["parts"]);
}

TEST(RunSet, SummaryRecordsTheStepAndNewtonSettingsTheResultDependsOn) {
  // A launch value is a result with its tolerance: summary.json records each setting that
  // changes the answer, here given as overrides so each must come through as set.
  const fs::path out = AbsentDir("set-solver");
  const ProgramResult r = RunProgram("run " + kRifled + kCoarse + " -q -o " + out.string() +
                                     " --set run.t_end=2e-4 --set solver.max_step=1e-5 --set solver.newton_tolerance=0.05"
                                     " --set solver.atol_multiplier=1e-3 --set solver.jacobian_max_turn=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto o = ReadJson(out / "summary.json")["inputs"]["solver_options"];
  EXPECT_EQ(o["max_step_s"].get<double>(), 1e-5);
  EXPECT_EQ(o["fixed_step_s"].get<double>(), 0.0);  // not set: IDA chooses its steps
  EXPECT_EQ(o["newton_tolerance"].get<double>(), 0.05);
  EXPECT_EQ(o["atol_multiplier"].get<double>(), 1e-3);
  EXPECT_EQ(o["jacobian_max_turn_rad"].get<double>(), 0.1);
}

TEST(Progress, SilentWhenStderrIsNotATerminal) {
  // popen gives the program a pipe: no progress line, however long the run.
  const fs::path out = AbsentDir("progress");
  const ProgramResult r = RunProgram("run " + kRifled + " -o " + out.string() + kCoarse);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("ETA"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
}

TEST(RunSet, BadOverrideIsBadInputNamingItAndWritesNothing) {
  for (const std::string o : {"band.rear.clearance=1", "part.projectile.material.E=-5", "part[0].material.E", "x..y=1"}) {
    const fs::path out = AbsentDir("set-bad");
    const ProgramResult r = RunProgram("run " + kRifled + " -o " + out.string() + " --set '" + o + "'");
    EXPECT_EQ(r.exit_code, 2) << o << ": " << r.output;
    EXPECT_NE(r.output.find("'" + o + "'"), std::string::npos) << "message names the override: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << o;
  }
}

TEST(RunParaView, FlagWithoutSnapshotTimesIsBadInputNamingTheKeyAndWritesNothing) {
  const fs::path out = AbsentDir("paraview-bad");  // the rifled case lists no snapshot_times
  const ProgramResult r = RunProgram("run " + kRifled + " -o " + out.string() + " --paraview");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("key 'output.paraview'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("output.snapshot_times"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// sweep.csv without the wall_time_s column (the one value that depends on the machine's load).
std::string CsvWithoutWallTime(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string f;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        fields.push_back(f);
        f.clear();
      } else {
        f += c;
      }
    }
    fields.push_back(f);
    if (wall < 0)
      for (size_t i = 0; i < fields.size(); ++i)
        if (fields[i] == "wall_time_s") wall = static_cast<int>(i);
    for (size_t i = 0; i < fields.size(); ++i)
      if (static_cast<int>(i) != wall) out += fields[i] + "|";
    out += "\n";
  }
  return out;
}

const std::string kTinySweep = std::string(SHOTDYN_TEST_DATA_DIR) + "/sweeps/tiny.toml";

TEST(Sweep, SameResultsWhateverTheJobsFailuresRecordedAndResumable) {
  const fs::path j1 = AbsentDir("sweep-j1"), j2 = AbsentDir("sweep-j2");
  const ProgramResult r1 = RunProgram("sweep " + kTinySweep + " -j 1 -o " + j1.string());
  // Exit 3: two runs are meant to fail (20 solver steps); the others still run.
  ASSERT_EQ(r1.exit_code, 3) << r1.output;
  const ProgramResult r2 = RunProgram("sweep " + kTinySweep + " -j 2 -q -o " + j2.string());
  ASSERT_EQ(r2.exit_code, 3) << r2.output;
  const std::string a = CsvWithoutWallTime(j1 / "sweep.csv");
  EXPECT_EQ(a, CsvWithoutWallTime(j2 / "sweep.csv")) << "every value but the wall time is the same at -j 1 and -j 2";

  // Rows in run order; grid with the first key slowest; failures carry the solver's message.
  std::ifstream in(j1 / "sweep.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("run,status,solver.max_steps,part.projectile.material.E,shot_exited,", 0), 0u) << header;
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);
  // Factors 0.8 and 1.2 of the base E = 205e9 (cases/rifled_30mm.toml).
  EXPECT_EQ(rows[0].rfind("0,failed,20,1.64e+11,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1,failed,20,2.46e+11,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("2,ok,100000,1.64e+11,true,", 0), 0u) << rows[2];
  EXPECT_EQ(rows[3].rfind("3,ok,100000,2.46e+11,true,", 0), 0u) << rows[3];
  EXPECT_NE(rows[0].find("step"), std::string::npos) << "the failure's message: " << rows[0];
  EXPECT_TRUE(fs::exists(j1 / "run_0003" / "summary.json"));
  EXPECT_TRUE(fs::exists(j1 / "logs" / "run_0000.log"));

  // Resume: complete runs are not rerun (their summary.json is left untouched), failed ones are.
  const auto stamp = fs::last_write_time(j1 / "run_0002" / "summary.json");
  fs::remove_all(j1 / "run_0003");  // as if interrupted before run 3 finished
  const ProgramResult r3 = RunProgram("sweep " + kTinySweep + " -j 2 -o " + j1.string());
  ASSERT_EQ(r3.exit_code, 3) << r3.output;
  EXPECT_NE(r3.output.find("1 resumed"), std::string::npos) << r3.output;
  EXPECT_EQ(fs::last_write_time(j1 / "run_0002" / "summary.json"), stamp);
  EXPECT_EQ(CsvWithoutWallTime(j1 / "sweep.csv"), a);

  if (!HaveMatplotlib()) return;
  const ProgramResult p = RunProgram("plot " + j1.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(fs::exists(j1 / "plots" / "sensitivity_part.projectile.material.E.png")) << p.output;
}

#ifdef SHOTDYN_MPIEXEC
TEST(Sweep, UnderMpirunGivesTheSameCsv) {
  const fs::path serial = AbsentDir("sweep-serial"), mpi = AbsentDir("sweep-mpi");
  ASSERT_EQ(RunProgram("sweep " + kTinySweep + " -j 1 -q -o " + serial.string()).exit_code, 3);
  // As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks share fewer cores.
  const std::string cmd = std::string(SHOTDYN_MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 " + SHOTDYN_PROGRAM +
                          " sweep " + kTinySweep + " -j 1 -q -o " + mpi.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  EXPECT_EQ(WEXITSTATUS(status), 3) << "rank 0's exit code: two runs fail by design";
  EXPECT_EQ(CsvWithoutWallTime(mpi / "sweep.csv"), CsvWithoutWallTime(serial / "sweep.csv"));
  // Round-robin over 2 ranks: both ranks ran runs (the run folders are there either way).
  for (const char* run : {"run_0000", "run_0001", "run_0002", "run_0003"}) EXPECT_TRUE(fs::exists(mpi / run)) << run;
}
#endif

// `sensitivity = [KEY]` in a sweep file: every run computes its sensitivities to KEY and
// sweep.csv carries d(q)/d(KEY) and the elasticities, the runs' own summary values.
TEST(Sweep, RequestsSensitivitiesPerRun) {
  const fs::path out = AbsentDir("sweep-sens");
  const ProgramResult r =
      RunProgram("sweep " + std::string(SHOTDYN_TEST_DATA_DIR) + "/sweeps/sensitivity.toml -j 1 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "sweep.csv");
  std::string header, line;
  std::getline(in, header);
  const std::string column = "d(pitch_rate_rad_s)/d(band.driving.stiffness)";
  const auto fields = [](const std::string& text) {
    std::vector<std::string> f;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    return f;
  };
  const std::vector<std::string> names = fields(header);
  const auto at = std::find(names.begin(), names.end(), column);
  ASSERT_NE(at, names.end()) << header;
  const size_t c = static_cast<size_t>(at - names.begin());
  for (int run = 0; run < 2; ++run) {
    ASSERT_TRUE(std::getline(in, line));
    const std::vector<std::string> row = fields(line);
    ASSERT_GT(row.size(), c) << line;
    const nlohmann::json summary = ReadJson(out / ("run_000" + std::to_string(run)) / "summary.json");
    const double expected =
        summary["sensitivity"]["derivatives"]["band.driving.stiffness"]["pitch_rate_rad_s"].get<double>();
    ASSERT_NE(expected, 0.0);
    // The CSV holds FormatDouble's significant digits of the same number.
    EXPECT_NEAR(std::stod(row[c]), expected, 1e-9 * std::abs(expected)) << line;
  }
}

TEST(Sweep, BadSweepIsBadInputNamingTheKeyAndWritesNothing) {
  const fs::path dir = FreshDir("sweep-bad");
  const std::string base = std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[[vary]]\nkey = \"part.shell.material.E\"\nvalues = [1e9]\n", "vary[0].key"},
      {"[[vary]]\nkey = \"part.projectile.material.E\"\nfactors = [-1]\n", "part[0].material.E"},
  };
  for (const auto& [body, expect] : cases) {
    std::ofstream(dir / "s.toml") << "base = \"" << base << "\"\n" << body;
    const fs::path out = dir / "out";
    const ProgramResult r = RunProgram("sweep " + (dir / "s.toml").string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("s.toml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Plot, RunFiguresAppear) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib (python3-matplotlib)";
  const fs::path out = AbsentDir("plot-run");
  ASSERT_EQ(
      RunProgram("run " + kRifled + " -q -o " + out.string() + " --set 'output.snapshot_times=[1e-3, 2e-3]'" + kCoarse).exit_code,
      0);
  const ProgramResult r = RunProgram("plot " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* png : {"pitch_yaw.png", "bounce.png", "bounce_velocity.png", "angular_rates.png", "band_forces.png",
                          "spin.png", "orbit.png", "deformed_shape.png"})
    EXPECT_GT(fs::file_size(out / "plots" / png), 1000u) << png << "\n" << r.output;
  // No barrel, no barrel figures (a tank-gun run draws them: shotdyn_barrel_outputs_test.cpp).
  for (const char* png : {"muzzle.png", "recoil.png", "support_forces.png", "barrel_shapes.png"})
    EXPECT_FALSE(fs::exists(out / "plots" / png)) << png;
  EXPECT_FALSE(fs::exists(out / "snapshots" / "barrel_000.csv"));
  EXPECT_EQ(RunProgram("plot " + AbsentDir("plot-empty").string()).exit_code, 2);
}

TEST(UserLoad, UnregisteredTypeIsBadInputListingTheRegistered) {
  const fs::path dir = FreshDir("user-load");
  std::ofstream(dir / "u.toml") << "[run]\nt_end = 0.001\n[[part]]\nname = \"rod\"\nelements = 4\n"
                                   "[part.material]\nE = 2e11\nnu = 0.3\nrho = 7800.0\n"
                                   "[[part.section]]\nlength = 0.5\nouter_diameter = 0.01\n"
                                   "[[user_load]]\ntype = \"tip_spring\"\n[user_load.parameters]\nk = 1.0\nmode = \"y\"\n"
                                   "table = [1, 2]\n";
  const ProgramResult r = RunProgram("run " + (dir / "u.toml").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("user_load[0].type"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'tip_spring'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ofstream(dir / "bad.toml") << "[run]\nt_end = 0.001\n[[part]]\nname = \"rod\"\nelements = 4\n"
                                     "[part.material]\nE = 2e11\nnu = 0.3\nrho = 7800.0\n"
                                     "[[part.section]]\nlength = 0.5\nouter_diameter = 0.01\n"
                                     "[[user_load]]\ntype = \"x\"\nparameters = {k = true}\n";
  const ProgramResult b = RunProgram("run " + (dir / "bad.toml").string());
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_NE(b.output.find("user_load[0].parameters.k"), std::string::npos) << b.output;
}

TEST(Info, FreeFreeRodMatchesEulerBernoulliAndMassProperties) {
  const fs::path dir = FreshDir("info");
  // A slender (L/D = 100) steel rod: 1 m, 10 mm, pinned at its rear node so that `info`
  // must drop the pin to report free–free modes.
  std::ofstream(dir / "rod.toml") << "[run]\nt_end = 0.01\n[[part]]\nname = \"rod\"\nelements = 40\nbase_x = 0.2\n"
                                     "[part.material]\nE = 2e11\nnu = 0.3\nrho = 7800.0\n"
                                     "[[part.section]]\nlength = 1.0\nouter_diameter = 0.01\n"
                                     "[[pin]]\nnode = 0\nmode = \"axis\"\n";
  const ProgramResult r = RunProgram("info " + (dir / "rod.toml").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto doc = nlohmann::json::parse(r.output);
  const double pi = 3.141592653589793, d = 0.01, area = pi * d * d / 4, mass = 7800.0 * area * 1.0;
  // Lumped masses add up to ρAL exactly (to rounding); the CG of a uniform rod is its middle.
  EXPECT_NEAR(doc["shot"]["mass_kg"].get<double>(), mass, 1e-12 * mass);
  EXPECT_NEAR(doc["shot"]["cg_x_m"].get<double>(), 0.7, 1e-12);
  EXPECT_EQ(doc["parts"][0]["nodes"].get<int>(), 41);
  EXPECT_EQ(doc["dae"]["size"].get<int>(), 41 * 13 + doc["dae"]["multipliers"].get<int>());
  EXPECT_GT(doc["dae"]["jacobian_nonzeros"].get<long>(), 41 * 13);
  // Free–free Euler–Bernoulli: ω₁ = (4.73004)² √(EI/(ρA L⁴)), √(EI/ρA) = (D/4)√(E/ρ). The
  // Timoshenko beam with rotary inertia is lower by ~(1 + c r²k²) ≈ 1e-4 at L/D = 100, and 40
  // lumped-mass elements add ≈ 0.3 % (validation/modal measured ≤ 0.44 % at 50 elements):
  // 1 % holds both with margin.
  const double f1 = 4.73004 * 4.73004 * (d / 4) * std::sqrt(2e11 / 7800.0) / (2 * pi);
  const auto f = doc["free_free"]["frequencies_hz"];
  ASSERT_GE(f.size(), 2u) << r.output;
  EXPECT_NEAR(f[0].get<double>(), f1, 0.01 * f1) << r.output;
  EXPECT_NEAR(doc["free_free"]["critical_whirl_rev_s"].get<double>(), f[0].get<double>(), 1e-12);
  // Second free–free bending mode, βL = 7.85320 (the y/z pairs are merged, so it comes next
  // unless an axial or torsion mode is lower: those are at > 1 kHz here).
  const double f2 = f1 * (7.85320 * 7.85320) / (4.73004 * 4.73004);
  EXPECT_NEAR(f[1].get<double>(), f2, 0.01 * f2) << r.output;

  const ProgramResult text = RunProgram("info " + (dir / "rod.toml").string());
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.output.find("critical whirl speed"), std::string::npos) << text.output;
  EXPECT_EQ(RunProgram("info " + (dir / "rod.toml").string() + " --set part.rod.elements=0").exit_code, 2);
}

}  // namespace
}  // namespace shotdyn::test
