// Case overrides (--set): every path form reaches the key it names, the overridden
// value is validated like file input, and a bad path or value names the override.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lib/io/case_overrides.h"
#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};

// Two named parts so selection by index and by name can be told apart.
constexpr const char* kTwoParts = R"(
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

[[part]]
name = "tube"
elements = 4
base_x = 0.6
[part.material]
E = 7e10
nu = 0.3
rho = 2800
[[part.section]]
length = 0.2
outer_diameter = 0.04
inner_diameter = 0.02
[[part.section]]
length = 0.1
outer_diameter = 0.03

[output]
snapshot_times = [0.005, 0.01]
)";

CaseSpec Read(const std::vector<std::string>& texts) {
  std::vector<CaseOverride> overrides;
  for (const auto& t : texts) overrides.push_back(ParseOverride(t));
  return ReadCaseString(kTwoParts, "two.toml", kSolvers, overrides);
}

std::string ErrorOf(const std::vector<std::string>& texts) {
  try {
    (void)Read(texts);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CaseOverrides, ParseSplitsAtTheFirstEqualsAndTrims) {
  const CaseOverride o = ParseOverride(" run.solver = \"a=b\" ");
  EXPECT_EQ(o.key, "run.solver");
  EXPECT_EQ(o.value, "\"a=b\"");
  EXPECT_THROW((void)ParseOverride("run.solver"), InputError);
  EXPECT_THROW((void)ParseOverride("=3"), InputError);
  EXPECT_THROW((void)ParseOverride("run.t_end="), InputError);
}

TEST(CaseOverrides, IndexNameAndBracketFormsReachTheSameKey) {
  EXPECT_EQ(Read({"part[1].material.E=5e10"}).parts[1].material.youngs_modulus_pa, 5e10);
  EXPECT_EQ(Read({"part.1.material.E=5e10"}).parts[1].material.youngs_modulus_pa, 5e10);
  EXPECT_EQ(Read({"part.tube.material.E=5e10"}).parts[1].material.youngs_modulus_pa, 5e10);
  EXPECT_EQ(Read({"part[tube].material.E=5e10"}).parts[1].material.youngs_modulus_pa, 5e10);
  const CaseSpec s = Read({"part.tube.section[1].outer_diameter=0.035"});
  EXPECT_EQ(s.parts[1].sections[1].outer_diameter_m, 0.035);
  EXPECT_EQ(s.parts[0].material.youngs_modulus_pa, 2e11) << "the other part is untouched";
}

TEST(CaseOverrides, ValuesOfEveryTypeAndBareStrings) {
  EXPECT_EQ(Read({"run.solver=\"ida-dense\""}).run.solver, "ida-dense");
  EXPECT_EQ(Read({"run.solver=ida-dense"}).run.solver, "ida-dense");
  EXPECT_EQ(Read({"part.rod.elements=20"}).parts[0].elements, 20);
  EXPECT_EQ(Read({"output.snapshot_times[1]=0.015"}).output.snapshot_times_s[1], 0.015);
  EXPECT_EQ(Read({"output.snapshot_times=[0.001]"}).output.snapshot_times_s.size(), 1u);
  // Later overrides win; a missing optional table is created.
  EXPECT_EQ(Read({"run.t_end=0.03", "run.t_end=0.04"}).run.t_end_s, 0.04);
  EXPECT_EQ(Read({"part.rod.damping.nodal_linear=2.5"}).parts[0].damping.nodal_linear_per_s, 2.5);
}

TEST(CaseOverrides, OverriddenValuesAreValidatedAndTheMessageNamesTheOverride) {
  const std::string e = ErrorOf({"part.tube.material.E=-1"});
  EXPECT_NE(e.find("part[1].material.E"), std::string::npos) << e;
  EXPECT_NE(e.find("positive"), std::string::npos) << e;
  EXPECT_NE(e.find("override 'part.tube.material.E=-1'"), std::string::npos) << e;
  const std::string typo = ErrorOf({"part[0].materail.E=1"});
  EXPECT_NE(typo.find("did you mean 'material'"), std::string::npos) << typo;
  EXPECT_NE(typo.find("override 'part[0].materail.E=1'"), std::string::npos) << typo;
  const std::string type = ErrorOf({"part.rod.elements=many"});
  EXPECT_NE(type.find("override 'part.rod.elements=many'"), std::string::npos) << type;
}

TEST(CaseOverrides, BadPathsNameTheOverride) {
  auto expect = [](const std::string& o, const std::string& part) {
    const std::string e = ErrorOf({o});
    EXPECT_NE(e.find("override '" + o + "'"), std::string::npos) << e;
    EXPECT_NE(e.find(part), std::string::npos) << e;
  };
  expect("part[2].material.E=1", "out of range");
  expect("part.shaft.material.E=1", "names: 'rod', 'tube'");
  expect("run.t_end.x=1", "is a value");
  expect("part[0.material.E=1", "unclosed");
  expect("run..t_end=1", "empty segment");
}

TEST(CaseOverrides, NumberAtKeyAndTextRoundTrip) {
  EXPECT_EQ(NumberAtKey(kTwoParts, "two.toml", "part.tube.material.E"), 7e10);
  EXPECT_EQ(NumberAtKey(kTwoParts, "two.toml", "part[0].elements"), 9.0);
  EXPECT_TRUE(IsIntegerAtKey(kTwoParts, "two.toml", "part[0].elements"));
  EXPECT_FALSE(IsIntegerAtKey(kTwoParts, "two.toml", "run.t_end"));
  EXPECT_THROW((void)NumberAtKey(kTwoParts, "two.toml", "run.solver"), InputError);
  EXPECT_THROW((void)NumberAtKey(kTwoParts, "two.toml", "part.rod.damping.nodal_linear"), InputError);
  // The overridden document written out reads back to the overridden case.
  const std::string text = ApplyOverridesToText(kTwoParts, "two.toml", {ParseOverride("part.rod.material.rho=8000")});
  EXPECT_EQ(ReadCaseString(text, "copy.toml", kSolvers).parts[0].material.density_kg_m3, 8000.0);
}

}  // namespace
}  // namespace shotdyn
