// ContactOnsetCounter: counts a band's transitions into contact, in bore only, never the
// contact it starts in, and finds the bands by their penetration channels.

#include <gtest/gtest.h>

#include "models/output/contact_onsets.h"

namespace shotdyn {
namespace {

TEST(ContactOnsets, CountsEachEntryIntoContactInBore) {
  const std::vector<std::string> names = {"band.front.normal_force_N", "band.front.penetration_m",
                                          "band.driving.penetration_m", "base_pressure_pa"};
  ContactOnsetCounter c(names);
  ASSERT_EQ(c.Onsets().size(), 2U);
  EXPECT_EQ(c.Onsets()[0].band, "front");
  EXPECT_EQ(c.Onsets()[1].band, "driving");
  // front: out, in (onset at t = 1), out, in (onset at t = 3), in, out; driving: in from the start (an
  // interference fit: no onset), then out and in again after the shot has left (not counted).
  const double front[] = {-1e-4, 2e-5, -3e-6, 1e-6, 5e-6, -1e-5};
  const double driving[] = {3e-5, 3e-5, 2e-5, 1e-5, -1e-6, 1e-6};
  for (int k = 0; k < 6; ++k) c.Observe(k, std::vector<double>{0.0, front[k], driving[k], 0.0}, k < 5);
  EXPECT_EQ(c.Onsets()[0].times_s, (std::vector<double>{1.0, 3.0}));
  EXPECT_TRUE(c.Onsets()[1].times_s.empty());
}

}  // namespace
}  // namespace shotdyn
