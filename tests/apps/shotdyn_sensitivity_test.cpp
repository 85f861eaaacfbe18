// `shotdyn sensitivity` (apps/shotdyn/sensitivity_command.cpp): outputs on a short rod, and
// bad input (unknown key, a key the residual is not affine in, a solver other than ida-klu)
// exiting 2 with the key named and nothing written.

#include <gtest/gtest.h>

#include <cmath>

#include "program_runner.h"

namespace shotdyn::test {
namespace {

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
  // elasticity = (p / q) dq/dp with p = 200 GPa.
  const nlohmann::json row = ReadJson(out / "summary.json")["sensitivity"]["rows"][7];  // rod.node[3].z_m
  EXPECT_NEAR(row["elasticity"].get<double>(),
              200e9 / row["value"].get<double>() * row["dq_dp"].get<double>(), 1e-9 * std::abs(row["elasticity"].get<double>()));
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_TRUE(summary.contains("sensitivity"));
  // 3 history nodes (rear, middle, front) × 6 state quantities, one parameter.
  EXPECT_EQ(summary["sensitivity"]["rows"].size(), 18u);
}

TEST(SensitivityCommand, BadInputExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path dir = FreshDir("sens_bad");
  const fs::path file = WriteRodCase(dir, "rod", 0.01);
  const fs::path dense = WriteRodCase(dir, "dense", 0.01, "solver = \"ida-dense\"");
  struct Case {
    std::string args, named;
  };
  for (const Case& c : {Case{file.string() + " --param part.rod.material.Q", "material.Q"},
                        Case{file.string() + " --param part.rod.material.nu", "part.rod.material.nu"},
                        Case{file.string() + " --param part.rod.material.E --param part.rod.bow.amplitude_y",
                             "part.rod.bow.amplitude_y"},
                        Case{dense.string() + " --param part.rod.material.E", "run.solver"}}) {
    const fs::path out = AbsentDir("sens_bad_out");
    const ProgramResult r = RunProgram("sensitivity " + c.args + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace shotdyn::test
