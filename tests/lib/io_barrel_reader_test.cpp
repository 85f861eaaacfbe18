// The [barrel] reader: values, defaults, the bore radius it sets, and its cross-checks with
// the bore and the bands (the bad inputs themselves are in tests/data/cases/bad/barrel_*.toml).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};
const std::string kDroopCase = std::string(SHOTDYN_SOURCE_DIR) + "/validation/barrel_droop/barrel_droop.toml";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("shotdyn-barrel-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string CaseWithBarrel(const std::string& sections_csv, const std::string& barrel_extra) {
  return R"(
[run]
t_end = 0.01
[[part]]
name = "body"
elements = 4
base_x = 0.6
[part.material]
E = 2e11
nu = 0.3
rho = 7800
[[part.section]]
length = 0.3
outer_diameter = 0.11
[bore]
origin_x = 0.5
muzzle_x = 5.0
[barrel]
sections = ")" + sections_csv + R"("
elements = 20
rear_x = 0.0
[barrel.material]
E = 2.07e11
nu = 0.29
rho = 7850
)" + barrel_extra;
}

TEST(BarrelReader, DroopCaseHasTheValuesWrittenInIt) {
  const CaseSpec spec = ReadCaseFile(kDroopCase, kSolvers);
  const BarrelSpec& b = spec.barrel;
  ASSERT_TRUE(b.present);
  EXPECT_EQ(b.elements, 100);
  ASSERT_EQ(b.section_x_m.size(), 6U);
  EXPECT_DOUBLE_EQ(b.section_x_m[2], 0.5);  // the step's second row
  EXPECT_DOUBLE_EQ(b.section_outer_m[2], 0.27);
  EXPECT_DOUBLE_EQ(b.Length_m(), 5.0);
  EXPECT_DOUBLE_EQ(b.material.shear_modulus_pa, 207e9 / (2 * 1.29));
  EXPECT_DOUBLE_EQ(b.breech.mass_kg, 800.0);
  EXPECT_DOUBLE_EQ(b.breech.inertia_y_kg_m2, 40.0);
  EXPECT_DOUBLE_EQ(b.breech.cg_x_m, 0.15);
  ASSERT_EQ(b.bearings.size(), 2U);
  EXPECT_DOUBLE_EQ(b.bearings[1].x_m, 1.8);
  EXPECT_DOUBLE_EQ(b.bearings[1].stiffness, 2e9);
  EXPECT_DOUBLE_EQ(b.bearings[1].smoothing_m, 1e-9);
  EXPECT_TRUE(b.droop);
  // The barrel's bore (0.12 m) sets the bore radius.
  EXPECT_DOUBLE_EQ(spec.bore.radius_m, 0.06);
}

TEST(BarrelReader, OmittedKeysGetTheirDefaults) {
  const std::string csv = WriteTemp("uniform.csv", "x, outer_diameter, inner_diameter\n0, 0.2, 0.12\n5, 0.2, 0.12\n");
  std::string text = CaseWithBarrel(csv, "");
  const std::string rear = "rear_x = 0.0\n";
  text.replace(text.find(rear), rear.size(), "");
  const CaseSpec spec = ReadCaseString(text, "barrel.toml", kSolvers);
  const BarrelSpec& b = spec.barrel;
  EXPECT_DOUBLE_EQ(b.rear_x_m, 0.5);  // bore.origin_x
  EXPECT_TRUE(b.bearings.empty());
  EXPECT_DOUBLE_EQ(b.breech.mass_kg, 0.0);
  EXPECT_DOUBLE_EQ(b.recoil.stiffness_n_m, 0.0);
  EXPECT_DOUBLE_EQ(b.recoil.roll_stiffness_n_m_rad, 0.0);  // 0 = the default, from the barrel's GJ/L
  EXPECT_TRUE(b.profile_x_m.empty());
  EXPECT_TRUE(b.breech_pressure);
  EXPECT_TRUE(b.droop);
}

// Text read from a case file elsewhere (what `shotdyn sensitivity` re-reads for its shifted
// models): a relative CSV path resolves against the case_dir given, not the current
// directory, and without it the missing file is an error at the key.
TEST(BarrelReader, RelativeTablePathsResolveAgainstTheCaseDirGiven) {
  const std::string csv = WriteTemp("relative.csv", "x, outer_diameter, inner_diameter\n0, 0.2, 0.12\n5, 0.2, 0.12\n");
  const std::filesystem::path path(csv);
  const std::string text = CaseWithBarrel(path.filename().string(), "");
  const CaseSpec spec = ReadCaseString(text, "barrel.toml", kSolvers, {}, path.parent_path().string());
  EXPECT_EQ(spec.barrel.section_x_m.size(), 2u);
  EXPECT_EQ(spec.barrel.sections_file, csv);  // the resolved path is stored
  try {
    (void)ReadCaseString(text, "barrel.toml", kSolvers);
    ADD_FAILURE() << "the relative CSV was found in the current directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "barrel.sections");
  }
}

TEST(BarrelReader, NoBarrelLeavesTheSpecEmpty) {
  const CaseSpec spec = ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/apfsds_120mm.toml", kSolvers);
  EXPECT_FALSE(spec.barrel.present);
  EXPECT_TRUE(spec.barrel.section_x_m.empty());
}

TEST(BarrelReader, RecoilTableAndBearingKeys) {
  const std::string csv = WriteTemp("uniform2.csv", "x, outer_diameter, inner_diameter\n0, 0.2, 0.12\n5, 0.2, 0.12\n");
  const std::string table = WriteTemp("recoil.csv", "stroke, force\n0, 1e5\n0.3, 4e5\n");
  const CaseSpec spec = ReadCaseString(CaseWithBarrel(csv, "[barrel.recoil]\ntable = \"" + table +
                                                               "\"\ndamping = 2e4\n[[barrel.bearing]]\nx = 1.0\nstiffness = 1e9\n"
                                                               "clearance = 1e-4\nexponent = 1.5\ndamping = 100\n"),
                                       "barrel.toml", kSolvers);
  const BarrelSpec& b = spec.barrel;
  ASSERT_EQ(b.recoil.table_stroke_m.size(), 2U);
  EXPECT_DOUBLE_EQ(b.recoil.table_force_n[1], 4e5);
  EXPECT_DOUBLE_EQ(b.recoil.damping_n_s_m, 2e4);
  ASSERT_EQ(b.bearings.size(), 1U);
  EXPECT_DOUBLE_EQ(b.bearings[0].clearance_m, 1e-4);
  EXPECT_DOUBLE_EQ(b.bearings[0].exponent, 1.5);
  EXPECT_DOUBLE_EQ(b.bearings[0].damping_n_s_m, 100.0);
}

TEST(BarrelReader, RecoilTableRefusesAStiffnessBesideIt) {
  const std::string csv = WriteTemp("uniform3.csv", "x, outer_diameter, inner_diameter\n0, 0.2, 0.12\n5, 0.2, 0.12\n");
  const std::string table = WriteTemp("recoil2.csv", "stroke, force\n0, 1e5\n0.3, 4e5\n");
  try {
    (void)ReadCaseString(CaseWithBarrel(csv, "[barrel.recoil]\ntable = \"" + table + "\"\nstiffness = 1e6\n"), "barrel.toml",
                         kSolvers);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "barrel.recoil.stiffness");
  }
}

TEST(BarrelReader, ABarrelNeedsABore) {
  std::string text = CaseWithBarrel("none.csv", "");
  const std::string bore = "[bore]\norigin_x = 0.5\nmuzzle_x = 5.0\n";
  text.replace(text.find(bore), bore.size(), "");
  const std::string csv = WriteTemp("uniform4.csv", "x, outer_diameter, inner_diameter\n0, 0.2, 0.12\n5, 0.2, 0.12\n");
  text.replace(text.find("none.csv"), 8, csv);
  try {
    (void)ReadCaseString(text, "barrel.toml", kSolvers);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "barrel.sections");
    EXPECT_NE(std::string(e.what()).find("needs a [bore]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shotdyn
