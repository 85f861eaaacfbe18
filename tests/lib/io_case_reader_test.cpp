// Case reader: a complete case parses to the values written in it, omitted keys
// get their documented defaults, and errors name file, key and line.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};
const std::string kFullCase = std::string(SHOTDYN_TEST_DATA_DIR) + "/cases/good/full.toml";

// One part, only required keys.
constexpr const char* kMinimal = R"(
[run]
t_end = 0.02

[[part]]
name = "rod"
elements = 9

[part.material]
E = 2e11
nu = 0.25
rho = 7800

[[part.section]]
length = 0.5
outer_diameter = 0.02
)";

CaseSpec ReadMinimalWith(const std::string& extra) {
  return ReadCaseString(std::string(kMinimal) + extra, "minimal.toml", kSolvers);
}

// Runs `read` and returns the InputError it must throw.
template <class Read>
InputError ErrorOf(Read read) {
  try {
    read();
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", 0, "");
}

TEST(CaseReader, FullCaseHasTheValuesWrittenInIt) {
  const CaseSpec spec = ReadCaseFile(kFullCase, kSolvers);
  EXPECT_EQ(spec.source, kFullCase);
  EXPECT_EQ(spec.title, "Full example");
  EXPECT_EQ(spec.description, "Every key of the case format");

  EXPECT_EQ(spec.run.t_end_s, 0.01);
  EXPECT_EQ(spec.run.solver, "ida-dense");
  EXPECT_EQ(spec.run.spin_reference_part, "body");
  EXPECT_EQ(spec.run.spin_reference_node, 0);

  EXPECT_EQ(spec.solver.rtol, 1e-5);
  EXPECT_EQ(spec.solver.atol_position_m, 1e-10);
  EXPECT_EQ(spec.solver.atol_velocity_m_s, 1e-7);
  EXPECT_EQ(spec.solver.atol_orientation, 1e-8);
  EXPECT_EQ(spec.solver.atol_angular_velocity_rad_s, 1e-4);
  EXPECT_EQ(spec.solver.max_order, 4);
  EXPECT_EQ(spec.solver.max_steps, 200000);
  EXPECT_EQ(spec.solver.max_wall_time_s, 3600.0);  // from run.wall_clock_limit
  EXPECT_EQ(spec.solver.initial_step_s, 1e-8);
  EXPECT_EQ(spec.solver.max_step_s, 1e-5);

  ASSERT_EQ(spec.parts.size(), 2U);
  const PartSpec& body = spec.parts[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_EQ(body.elements, 40);
  EXPECT_EQ(body.base_x_m, 0.0);
  EXPECT_EQ(body.material.youngs_modulus_pa, 2.1e11);
  EXPECT_EQ(body.material.shear_modulus_pa, 2.1e11 / (2.0 * 1.3));  // G = E / (2 (1 + ν)), same operations
  EXPECT_EQ(body.material.density_kg_m3, 7850.0);
  ASSERT_EQ(body.sections.size(), 2U);
  EXPECT_EQ(body.sections[0].length_m, 0.2);
  EXPECT_EQ(body.sections[0].outer_diameter_m, 0.03);
  EXPECT_EQ(body.sections[0].inner_diameter_m, 0.01);
  EXPECT_EQ(body.sections[1].length_m, 0.3);
  EXPECT_EQ(body.sections[1].inner_diameter_m, 0.0);
  EXPECT_EQ(PartLength(body), 0.2 + 0.3);
  EXPECT_EQ(body.bow.shape, BowSpec::Shape::kTable);
  EXPECT_EQ(body.bow.table_x_m, (std::vector<double>{0.0, 0.25, 0.5}));
  EXPECT_EQ(body.bow.table_y_m, (std::vector<double>{0.0, 1e-4, 0.0}));
  EXPECT_EQ(body.bow.table_z_m, (std::vector<double>{0.0, 0.0, 0.0}));  // omitted column = zeros
  EXPECT_EQ(body.damping.nodal_linear_per_s, 1.5);
  EXPECT_EQ(body.damping.nodal_angular_per_s, 2.0);
  EXPECT_EQ(body.damping.stiffness_proportional_s, 1e-6);

  const PartSpec& sabot = spec.parts[1];
  EXPECT_EQ(sabot.name, "sabot");
  EXPECT_EQ(sabot.base_x_m, 0.5);
  EXPECT_EQ(sabot.material.shear_modulus_pa, 2.6e10);  // G given directly
  EXPECT_EQ(sabot.bow.shape, BowSpec::Shape::kHalfSine);
  EXPECT_EQ(sabot.bow.amplitude_y_m, 2e-5);
  EXPECT_EQ(sabot.bow.amplitude_z_m, -1e-5);
  EXPECT_EQ(sabot.damping.nodal_linear_per_s, 0.0);

  ASSERT_EQ(spec.pins.size(), 2U);
  EXPECT_EQ(spec.pins[0].at.part, "body");
  EXPECT_EQ(spec.pins[0].at.node, 0);
  EXPECT_FALSE(spec.pins[0].at.x_m.has_value());
  EXPECT_EQ(spec.pins[0].mode, PinSpec::Mode::kPoint);
  EXPECT_EQ(spec.pins[0].method, PinSpec::Method::kConstraint);
  EXPECT_EQ(spec.pins[1].at.x_m, 0.26);
  EXPECT_EQ(spec.pins[1].at.node, 21);  // round(0.26 / 0.5 · 40) = round(20.8)
  EXPECT_EQ(spec.pins[1].mode, PinSpec::Mode::kAxis);
  EXPECT_EQ(spec.pins[1].method, PinSpec::Method::kPenalty);
  EXPECT_EQ(spec.pins[1].stiffness_n_m, 1e8);
  EXPECT_EQ(spec.pins[1].damping_n_s_m, 50.0);

  ASSERT_EQ(spec.drives.size(), 2U);
  EXPECT_EQ(spec.drives[0].at.node, 0);
  EXPECT_EQ(spec.drives[0].spin_rate_rad_s, 100.0);
  EXPECT_EQ(spec.drives[0].spin_accel_rad_s2, 5e4);
  EXPECT_TRUE(spec.drives[0].table_t_s.empty());
  EXPECT_EQ(spec.drives[1].at.part, "sabot");
  EXPECT_EQ(spec.drives[1].at.node, 10);  // x = 0.1 = the sabot's front end
  EXPECT_EQ(spec.drives[1].table_t_s, (std::vector<double>{0.0, 0.005, 0.01}));
  EXPECT_EQ(spec.drives[1].table_rate_rad_s, (std::vector<double>{0.0, 200.0, 250.0}));

  ASSERT_EQ(spec.forces.size(), 1U);
  EXPECT_EQ(spec.forces[0].at.node, 40);
  EXPECT_EQ(spec.forces[0].fx_n, -1000.0);
  EXPECT_EQ(spec.forces[0].fy_n, 0.0);
  EXPECT_EQ(spec.forces[0].fz_n, 5.5);

  EXPECT_EQ(spec.initial.spin_rate_rad_s, 10.0);
  EXPECT_EQ(spec.initial.velocity_x_m_s, 1.0);
  EXPECT_EQ(spec.initial.velocity_y_m_s, 0.0);
  EXPECT_EQ(spec.initial.angular_velocity_y_rad_s, 0.5);
  EXPECT_EQ(spec.initial.angular_velocity_z_rad_s, -0.25);

  EXPECT_EQ(spec.output.interval_s, 1e-4);
  EXPECT_EQ(spec.output.snapshot_times_s, (std::vector<double>{0.0, 0.005, 0.01}));  // sorted, duplicate dropped
  ASSERT_EQ(spec.output.history_nodes.size(), 4U);
  EXPECT_EQ(spec.output.history_nodes[0].part, "body");  // integer items: the first part
  EXPECT_EQ(spec.output.history_nodes[1].node, 20);
  EXPECT_EQ(spec.output.history_nodes[2].part, "sabot");
  EXPECT_EQ(spec.output.history_nodes[2].node, 10);
  EXPECT_EQ(spec.output.history_nodes[3].x_m, 0.5);
  EXPECT_EQ(spec.output.history_nodes[3].node, 40);
}

TEST(CaseReader, OmittedKeysGetTheirDefaults) {
  const CaseSpec spec = ReadMinimalWith("");
  const SolverOptions defaults;
  EXPECT_EQ(spec.source, "minimal.toml");
  EXPECT_EQ(spec.title, "");
  EXPECT_EQ(spec.run.solver, "ida-klu");
  EXPECT_EQ(spec.run.spin_reference_part, "rod");
  EXPECT_EQ(spec.run.spin_reference_node, 0);
  EXPECT_EQ(spec.solver.rtol, defaults.rtol);
  EXPECT_EQ(spec.solver.atol_position_m, defaults.atol_position_m);
  EXPECT_EQ(spec.solver.max_order, defaults.max_order);
  EXPECT_EQ(spec.solver.max_wall_time_s, 0.0);  // no wall-clock limit unless asked
  EXPECT_EQ(spec.solver.max_steps, defaults.max_steps);
  EXPECT_EQ(spec.solver.max_step_s, defaults.max_step_s);
  const PartSpec& rod = spec.parts.at(0);
  EXPECT_EQ(rod.base_x_m, 0.0);
  EXPECT_EQ(rod.material.shear_modulus_pa, 2e11 / 2.5);
  EXPECT_EQ(rod.sections.at(0).inner_diameter_m, 0.0);
  EXPECT_EQ(rod.bow.shape, BowSpec::Shape::kNone);
  EXPECT_TRUE(spec.pins.empty());
  EXPECT_TRUE(spec.drives.empty());
  EXPECT_EQ(spec.initial.spin_rate_rad_s, 0.0);
  EXPECT_EQ(spec.output.interval_s, 0.02 / 1000.0);
  EXPECT_TRUE(spec.output.snapshot_times_s.empty());
  ASSERT_EQ(spec.output.history_nodes.size(), 3U);  // rear, middle, front
  EXPECT_EQ(spec.output.history_nodes[0].node, 0);
  EXPECT_EQ(spec.output.history_nodes[1].node, 4);
  EXPECT_EQ(spec.output.history_nodes[2].node, 9);
}

TEST(CaseReader, NodeReferenceWithoutPartUsesTheOnlyPart) {
  const CaseSpec spec = ReadMinimalWith("[[pin]]\nnode = 3\nmethod = \"penalty\"\n");
  EXPECT_EQ(spec.pins.at(0).at.part, "rod");
  EXPECT_EQ(spec.pins.at(0).at.node, 3);
  EXPECT_EQ(spec.pins.at(0).stiffness_n_m, 0.0);  // 0 = chosen by the model
}

TEST(CaseReader, SpinReferenceDefaultsToTheDrivenNode) {
  const CaseSpec spec = ReadMinimalWith("[[spin_drive]]\nnode = 9\nspin_rate = 1\n");
  EXPECT_EQ(spec.run.spin_reference_node, 9);
}

TEST(CaseReader, IntegersAreAcceptedWhereFloatsAreExpected) {
  const CaseSpec spec = ReadCaseString(
      "[run]\nt_end = 1\n[[part]]\nname = \"a\"\nelements = 2\n"
      "[part.material]\nE = 200000000000\nG = 80000000000\nrho = 7800\n"
      "[[part.section]]\nlength = 2\nouter_diameter = 1\n",
      "ints.toml", kSolvers);
  EXPECT_EQ(spec.run.t_end_s, 1.0);
  EXPECT_EQ(spec.parts.at(0).material.youngs_modulus_pa, 2e11);
  EXPECT_EQ(spec.parts.at(0).sections.at(0).length_m, 2.0);
}

TEST(CaseReader, StationAtTheFrontEndSurvivesRoundingOfTheSummedLength) {
  // 0.7 + 0.1 = 0.7999999999999999 in binary; x = 0.8 is the front end, not beyond it.
  const CaseSpec spec = ReadCaseString(
      "[run]\nt_end = 1\n[[part]]\nname = \"a\"\nelements = 8\n"
      "[part.material]\nE = 2e11\nnu = 0.3\nrho = 7800\n"
      "[[part.section]]\nlength = 0.7\nouter_diameter = 0.02\n"
      "[[part.section]]\nlength = 0.1\nouter_diameter = 0.02\n"
      "[part.bow]\nshape = \"table\"\nx = [0, 0.8]\ny = [0, 0]\n"
      "[[nodal_force]]\nx = 0.8\nforce = [1, 0, 0]\n",
      "sum.toml", kSolvers);
  EXPECT_EQ(spec.forces.at(0).at.node, 8);
}

TEST(CaseReader, UnknownKeySuggestsTheClosestKnownKey) {
  const InputError error = ErrorOf([] {
    (void)ReadCaseString("[run]\nt_end = 1\n\n[[part]]\nname = \"a\"\nelemnts = 10\n", "typo.toml", kSolvers);
  });
  EXPECT_EQ(error.file(), "typo.toml");
  EXPECT_EQ(error.key(), "part[0].elemnts");
  EXPECT_EQ(error.line(), 6);
  EXPECT_EQ(error.expectation(), "unknown key; did you mean 'elements'?");
  EXPECT_STREQ(error.what(), "typo.toml:6: key 'part[0].elemnts': unknown key; did you mean 'elements'?");
}

TEST(CaseReader, TransposedLettersCountAsOneEdit) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[[part.section]]\nlenght = 0.1\nouter_diameter = 0.02\n"); });
  EXPECT_EQ(error.key(), "part[0].section[1].lenght");
  EXPECT_EQ(error.expectation(), "unknown key; did you mean 'length'?");
}

TEST(CaseReader, UnknownKeyFarFromAnyKnownKeyListsTheKnownKeys) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[initial]\ntemperature = 300\n"); });
  EXPECT_EQ(error.key(), "initial.temperature");
  EXPECT_EQ(error.expectation(), "unknown key; expected one of 'spin_rate', 'velocity', 'angular_velocity'");
}

TEST(CaseReader, UnknownPartNameSuggestsTheClosestPart) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[[pin]]\npart = \"rood\"\nnode = 0\n"); });
  EXPECT_EQ(error.key(), "pin[0].part");
  EXPECT_EQ(error.expectation(), "no part named \"rood\"; did you mean \"rod\"? (parts: \"rod\")");
}

TEST(CaseReader, MissingFileIsAnInputErrorWithoutLine) {
  const InputError error = ErrorOf([] { (void)ReadCaseFile("/nonexistent/dir/case.toml", kSolvers); });
  EXPECT_EQ(error.file(), "/nonexistent/dir/case.toml");
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/dir/case.toml: cannot open the case file", 0), 0U)
      << error.what();
}

TEST(CaseReader, DirectoryIsNotACaseFile) {
  const InputError error = ErrorOf([] { (void)ReadCaseFile(SHOTDYN_TEST_DATA_DIR, kSolvers); });
  EXPECT_NE(error.expectation().find("it is a directory"), std::string::npos);
}

TEST(CaseReader, SyntaxErrorReportsTheParserLine) {
  const InputError error = ErrorOf([] { (void)ReadCaseString("title = \"x\"\n\n[run\nt_end = 1\n", "syntax.toml", kSolvers); });
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "");
  EXPECT_EQ(std::string(error.what()).rfind("syntax.toml:3: invalid TOML: ", 0), 0U) << error.what();
}

TEST(CaseReader, DefaultSolverMustBeAmongTheAcceptedOnes) {
  const InputError error = ErrorOf([] { (void)ReadCaseString(kMinimal, "minimal.toml", {"other"}); });
  EXPECT_EQ(error.key(), "run.solver");
  EXPECT_EQ(error.expectation(),
            "missing required key; expected one of \"other\" (the default \"ida-klu\" is not available)");
}

TEST(InputErrorFormat, OmitsLineWhenUnknownAndKeyWhenAbsent) {
  EXPECT_STREQ(InputError("case.toml", "part[0].material.E", 12, "expected a positive number [Pa], got -2e+11").what(),
               "case.toml:12: key 'part[0].material.E': expected a positive number [Pa], got -2e+11");
  EXPECT_STREQ(InputError("case.toml", "part", 0, "missing").what(), "case.toml: key 'part': missing");
  EXPECT_STREQ(InputError("case.toml", "", 3, "invalid TOML").what(), "case.toml:3: invalid TOML");
}

}  // namespace
}  // namespace shotdyn
