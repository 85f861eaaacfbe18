// `shotdyn sensitivity` and a case's [sensitivity] table (apps/shotdyn/sensitivity_command.cpp,
// run_command.cpp, models/sensitivity/sensitivity_outputs.cpp): the run's own outputs plus
// sensitivity.csv, sensitivity_history.csv and summary.json's `sensitivity` section, on a
// short rod and a coarse fired round; bad input (unknown key, non-numeric key, a key the
// model cannot differentiate exactly (the pressure's time to peak), a solver other than ida-klu, a bad [sensitivity] table) exiting
// 2 with the key named and nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "program_runner.h"

namespace shotdyn::test {
namespace {

bool HaveMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") == 0; }

TEST(SensitivityCommand, WritesCsvAndSummaryForARod) {
  const fs::path dir = FreshDir("sens_ok");
  const fs::path file = WriteRodCase(dir, "rod", 0.01);
  const fs::path out = AbsentDir("sens_ok_out");
  // --set applies before the parameter is read: E is differentiated at 200 GPa.
  const ProgramResult r = RunProgram("sensitivity " + file.string() +
                                     " --param part.rod.material.E --set part.rod.material.E=200e9 -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = ReadText(out / "sensitivity.csv");
  EXPECT_EQ(csv.rfind("parameter,quantity,value,dq_dp,elasticity\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("part.rod.material.E,rod.node[3].y_m,"), std::string::npos) << csv;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_TRUE(summary.contains("sensitivity")) << summary.dump(2);
  // The run's own summary is there too (a sensitivity run is a run).
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "history.csv"));
  // elasticity = (p / q) dq/dp with p = 200 GPa.
  const nlohmann::json row = summary["sensitivity"]["rows"][7];  // rod.node[3].z_m
  EXPECT_NEAR(row["elasticity"].get<double>(),
              200e9 / row["value"].get<double>() * row["dq_dp"].get<double>(), 1e-9 * std::abs(row["elasticity"].get<double>()));
  EXPECT_EQ(summary["sensitivity"]["derivatives"]["part.rod.material.E"]["rod.node[3].z_m"].get<double>(),
            row["dq_dp"].get<double>());
  // 3 history nodes (rear, middle, front) × 6 state quantities, one parameter.
  EXPECT_EQ(summary["sensitivity"]["rows"].size(), 18u);
  EXPECT_EQ(summary["sensitivity"]["parameters"][0]["value"].get<double>(), 200e9);
  // The case as run records the parameters, so `shotdyn run` of it repeats the study.
  EXPECT_NE(ReadText(out / "case.toml").find("part.rod.material.E"), std::string::npos);
}

TEST(SensitivityCommand, ACaseWithASensitivityTableRunsThemUnderShotdynRun) {
  const fs::path dir = FreshDir("sens_table");
  const fs::path file = WriteRodCase(dir, "rod", 0.01);
  std::ofstream(file, std::ios::app) << "\n[sensitivity]\nparams = [\"part.rod.material.rho\"]\nerror_test = false\n";
  const fs::path out = AbsentDir("sens_table_out");
  const ProgramResult r = RunProgram("run " + file.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_TRUE(summary.contains("sensitivity")) << summary.dump(2);
  EXPECT_EQ(summary["sensitivity"]["parameters"][0]["key"], "part.rod.material.rho");
  EXPECT_FALSE(summary["sensitivity"]["solver"]["error_test"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "sensitivity.csv"));
  // --param replaces the table's keys.
  const fs::path out2 = AbsentDir("sens_table_out2");
  const ProgramResult r2 =
      RunProgram("sensitivity " + file.string() + " --param part.rod.material.E -o " + out2.string());
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const nlohmann::json s2 = ReadJson(out2 / "summary.json");
  ASSERT_EQ(s2["sensitivity"]["parameters"].size(), 1u);
  EXPECT_EQ(s2["sensitivity"]["parameters"][0]["key"], "part.rod.material.E");
}

// A coarse fired round: launch values at exit with their sensitivities, and the histories.
TEST(SensitivityCommand, FiredRoundWritesExitSensitivitiesAndHistories) {
  const fs::path out = AbsentDir("sens_fired_out");
  const ProgramResult r = RunProgram(std::string("sensitivity ") + SHOTDYN_SOURCE_DIR +
                                     "/cases/rifled_30mm.toml --set part.projectile.elements=6 --set solver.rtol=1e-6"
                                     " --param band.driving.stiffness --param pressure.peak -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const nlohmann::json& sens = summary["sensitivity"];
  EXPECT_NE(sens["at"].get<std::string>().find("shot exit"), std::string::npos);
  // The exit value is the run's own launch value at exit.
  EXPECT_EQ(sens["values"]["pitch_rate_rad_s"].get<double>(), summary["launch"]["at_exit"]["pitch_rate_rad_s"].get<double>());
  // More pressure: the shot leaves earlier and faster (signs independent of the model details).
  EXPECT_LT(sens["derivatives"]["pressure.peak"]["t_exit_s"].get<double>(), 0.0);
  EXPECT_GT(sens["derivatives"]["pressure.peak"]["axial_velocity_m_s"].get<double>(), 0.0);
  const std::string history = ReadText(out / "sensitivity_history.csv");
  EXPECT_EQ(history.rfind("t_s,", 0), 0u);
  EXPECT_NE(history.find("d(pitch_rate_rad_s)/d(pressure.peak)"), std::string::npos);
  EXPECT_GT(std::count(history.begin(), history.end(), '\n'), 10);
  // `shotdyn plot` of the folder adds the tornado of elasticities and the histories.
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib (python3-matplotlib)";
  const ProgramResult plot = RunProgram("plot " + out.string());
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  for (const char* png : {"tornado.png", "sensitivity_history.png", "pitch_yaw.png"})
    EXPECT_GT(fs::file_size(out / "plots" / png), 1000u) << png << "\n" << plot.output;
}

// A bow amplitude is a key like any other (models/sensitivity/bow_tangent.h): the rod's
// nodes start on the bowed line, so the mid-span y moves with it from t = 0 (s(0) ≠ 0).
TEST(SensitivityCommand, ABowAmplitudeIsDifferentiated) {
  const fs::path dir = FreshDir("sens_bow");
  const fs::path file = WriteRodCase(dir, "rod", 0.01);
  const fs::path out = AbsentDir("sens_bow_out");
  const ProgramResult r = RunProgram("sensitivity " + file.string() + " --param part.rod.bow.amplitude_y -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const nlohmann::json& d = summary["sensitivity"]["derivatives"]["part.rod.bow.amplitude_y"];
  const double dy = d["rod.node[3].y_m"].get<double>(), dz = d["rod.node[3].z_m"].get<double>();
  // Mid-span of the bowed rod spinning at Ω = 100 rad/s, a fifth of its first bending frequency
  // (≈ 510 rad/s): the bow turns with the spin at radius d0 / (1 − 0.2²) ≈ 1.04 d0, plus a
  // transient of about 0.04 d0 from the start on the stress-free line, so the derivative
  // of that radius is 1.04 ± 0.05: checked within [0.9, 1.2] (without s(0) the sensitivity would
  // start at 0 and swing about 1.04 with an amplitude of 1.04, anywhere in [0, 2.1] at 10 ms).
  EXPECT_GT(std::hypot(dy, dz), 0.9) << d.dump(2);
  EXPECT_LT(std::hypot(dy, dz), 1.2) << d.dump(2);
}

TEST(SensitivityCommand, BadInputExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path dir = FreshDir("sens_bad");
  const fs::path file = WriteRodCase(dir, "rod", 0.01);
  const fs::path dense = WriteRodCase(dir, "dense", 0.01, "solver = \"ida-dense\"");
  const fs::path no_keys = WriteRodCase(dir, "no_keys", 0.01);
  const fs::path bad_table = WriteRodCase(dir, "bad_table", 0.01);
  std::ofstream(bad_table, std::ios::app) << "\n[sensitivity]\nparams = \"part.rod.material.E\"\n";
  // A key the model cannot differentiate exactly: the pressure curve's time to peak (its shape).
  const std::string rifled = std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml --set part.projectile.elements=6";
  struct Case {
    std::string args, named;
  };
  for (const Case& c : {Case{file.string() + " --param part.rod.material.Q", "material.Q"},
                        Case{file.string() + " --param part.rod.name", "part.rod.name"},  // not a number
                        Case{rifled + " --param pressure.time_to_peak", "pressure.time_to_peak"},
                        Case{rifled + " --param pressure.peak --param pressure.time_to_peak", "pressure.time_to_peak"},
                        Case{dense.string() + " --param part.rod.material.E", "run.solver"},
                        Case{no_keys.string(), "sensitivity.params"},
                        Case{bad_table.string(), "sensitivity.params"}}) {
    const fs::path out = AbsentDir("sens_bad_out");
    const ProgramResult r = RunProgram("sensitivity " + c.args + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // The same refusals from `shotdyn run` of a case whose table names a key it cannot take.
  const fs::path ttp_table = dir / "ttp_table.toml";
  fs::copy_file(std::string(SHOTDYN_SOURCE_DIR) + "/cases/rifled_30mm.toml", ttp_table);
  std::ofstream(ttp_table, std::ios::app) << "\n[sensitivity]\nparams = [\"pressure.time_to_peak\"]\n";
  const fs::path out = AbsentDir("sens_bad_run_out");
  const ProgramResult r = RunProgram("run " + ttp_table.string() + " --set part.projectile.elements=6 -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("pressure.time_to_peak"), std::string::npos) << r.output;
  // The refusal says which keys can be differentiated.
  EXPECT_NE(r.output.find("a part's nu, a band's tilt"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace shotdyn::test
