// Runs the real shotdyn program with each solver: an ODE-form solver refuses a case with
// constraint multipliers before running (exit 2, one line naming the file, the solver and
// why, nothing written), and runs the same rod pinned by penalties.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/apps/program_runner.h"

namespace shotdyn::test {
namespace {

// A short spinning bowed rod on two pins; `pin_method` "constraint" adds 2 × (3 + 2) = 10
// multipliers (point pin: 3 components, axis pin: 2; each a λ and a μ).
fs::path WriteCase(const fs::path& dir, const std::string& pin_method, const std::string& solver) {
  fs::create_directories(dir);
  const fs::path file = dir / "rod.toml";
  std::ofstream(file) << "[run]\nt_end = 0.002\nsolver = \"" << solver << "\"\n"
                      << "[solver]\nfixed_step = 1e-5\n"
                      << R"([[part]]
name = "rod"
elements = 6
[part.material]
E = 210e9
nu = 0.3
rho = 7850
[[part.section]]
length = 1.0
outer_diameter = 0.010
[part.bow]
shape = "half-sine"
amplitude_y = 1.0e-3
[[pin]]
node = 0
mode = "point"
method = ")" << pin_method << R"("
[[pin]]
x = 1.0
mode = "axis"
method = ")" << pin_method << R"("
[initial]
spin_rate = 127.549
)";
  return file;
}

class SolverChoice : public ::testing::TestWithParam<std::string> {};

TEST_P(SolverChoice, OdeFormSolversRefuseMultipliersBeforeRunning) {
  const std::string solver = GetParam();
  const fs::path dir = AbsentDir("solver-choice-" + solver + "-constraint");
  const fs::path file = WriteCase(dir, "constraint", solver);
  const fs::path out = dir / "out";
  const ProgramResult r = RunProgram("run " + file.string() + " -o " + out.string() + " --quiet");
  const bool ode_form = solver == "cvode-klu" || solver == "arkode-dopri5";
  if (!ode_form) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "summary.json"));
    return;
  }
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.filename().string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("solver '" + solver + "' cannot take this case"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("10 algebraic components"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("method = \"penalty\""), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one message line: " << r.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused case must write nothing";
}

TEST_P(SolverChoice, EverySolverRunsThePenaltyPinnedRod) {
  const std::string solver = GetParam();
  const fs::path dir = AbsentDir("solver-choice-" + solver + "-penalty");
  const fs::path file = WriteCase(dir, "penalty", "ida-klu");
  const fs::path out = dir / "out";
  // --solver overrides the case's run.solver.
  const ProgramResult r = RunProgram("run " + file.string() + " -o " + out.string() + " --quiet --solver " + solver);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string text = ReadText(out / "summary.json");
  EXPECT_NE(text.find("\"solver\": \"" + solver + "\""), std::string::npos) << text.substr(0, 400);
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, SolverChoice,
                         ::testing::Values("ida-klu", "ida-dense", "cvode-klu", "arkode-dopri5", "genalpha"),
                         [](const auto& param_info) {
                           std::string s = param_info.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace shotdyn::test
