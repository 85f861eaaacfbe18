// The checks the case reader and the model builder share (lib/io/case_checks.h), from the
// builder's side: a CaseSpec filled in C++, bypassing the reader, is refused with
// std::invalid_argument naming the key and saying what the reader says (the reader's side,
// exit 2 at the key's line, is in tests/data/cases/bad: band_without_bore,
// rifling_unknown_band, interface_same_part, interface_rigid_part,
// pressure_area_required_without_bore).

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "lib/io/case_checks.h"
#include "lib/io/case_reader.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

CaseSpec Read(const std::string& file) {
  return ReadCaseFile(std::string(SHOTDYN_SOURCE_DIR) + "/cases/" + file, SolverNames());
}

CaseSpec Apfsds() { return Read("apfsds_120mm.toml"); }

/// The builder's message for `spec`, or "" when it builds.
std::string BuildError(const CaseSpec& spec) {
  try {
    const ShotModel model(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

void ExpectRefused(const CaseSpec& spec, const std::string& key, const std::string& words) {
  const std::string error = BuildError(spec);
  EXPECT_EQ(error.rfind("key '" + key + "': ", 0), 0u) << error;
  EXPECT_NE(error.find(words), std::string::npos) << error;
}

TEST(BuilderChecks, BandsWithoutABore) {
  CaseSpec c = Apfsds();
  c.bore = BoreSpec{};
  ExpectRefused(c, "band", "a band needs a [bore] to bear on");
  EXPECT_EQ(BuildError(c).substr(std::string("key 'band': ").size()),
            case_checks::BandsWithoutBore(c.bands.size(), c.bore));  // the reader's words
}

TEST(BuilderChecks, RiflingBandThatDoesNotExist) {
  CaseSpec c = Read("rifled_30mm.toml");
  ASSERT_EQ(BuildError(c), "");
  c.rifling.band = "drivng";
  ExpectRefused(c, "bore.rifling.band", "no band named \"drivng\"; did you mean \"driving\"?");
}

TEST(BuilderChecks, InterfaceJoiningAPartToItself) {
  CaseSpec c = Apfsds();
  c.interfaces[0].inner = c.interfaces[0].outer;
  ExpectRefused(c, "interface[0].inner", "got the same part (an interface joins two different parts)");
}

TEST(BuilderChecks, InterfaceOnAnUnknownPart) {
  CaseSpec c = Apfsds();
  c.interfaces[0].outer = "sabbot";
  ExpectRefused(c, "interface[0].outer", "no part named \"sabbot\"");
}

TEST(BuilderChecks, InterfaceOnARigidPartUnlessTheShotIsFused) {
  CaseSpec c = Apfsds();
  for (PartSpec& p : c.parts)
    if (p.name == c.interfaces[0].inner) p.model = PartSpec::Model::kRigid;
  ExpectRefused(c, "interface[0].inner", "an interface cannot join a rigid part");
  c.run.shot_model = RunSpec::ShotModel::kRigid;  // the fused shot ignores its interfaces
  EXPECT_EQ(BuildError(c), "");
}

TEST(BuilderChecks, PressureAreaDefaultsToTheBoreAndIsRequiredWithoutOne) {
  CaseSpec given = Apfsds();
  CaseSpec defaulted = given;
  given.pressure.area_m2 = std::numbers::pi * given.bore.radius_m * given.bore.radius_m;  // π r², written here
  defaulted.pressure.area_m2 = 0.0;                                                        // not given
  const ShotModel a(given), b(defaulted);
  std::vector<double> y(static_cast<size_t>(a.Size())), yp(y.size()), ra(y.size()), rb(y.size());
  a.InitialState(0.0, y, yp);
  ASSERT_EQ(a.Residual(1e-3, y, yp, ra), EvalStatus::kOk);
  ASSERT_EQ(b.Residual(1e-3, y, yp, rb), EvalStatus::kOk);
  EXPECT_EQ(ra, rb);  // exact: the same area, so the same pressure force to the bit

  CaseSpec no_bore = defaulted;
  no_bore.bore = BoreSpec{};
  no_bore.bands.clear();  // bands need a bore (checked first)
  ExpectRefused(no_bore, "pressure.area", "required without a [bore]");
}

}  // namespace
}  // namespace shotdyn
