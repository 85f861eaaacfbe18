// SolverOptions::IsValid: the one check every solver makes when created.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "lib/solve/solver.h"

namespace shotdyn {
namespace {

std::string ErrorOf(const std::function<void(SolverOptions&)>& change) {
  SolverOptions options;
  change(options);
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(options.IsValid(nullptr));  // a null error pointer is allowed
  return error;
}

TEST(SolverOptions, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(SolverOptions{}.IsValid(&error));
  EXPECT_EQ(error, "untouched");
}

TEST(SolverOptions, EachOutOfRangeOptionIsNamedWithItsValueAndExpectation) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.rtol = -1.0; }), "SolverOptions::rtol = -1: expected a finite value > 0");
  EXPECT_EQ(ErrorOf([&](SolverOptions& o) { o.atol_orientation = nan; }).rfind("SolverOptions::atol_orientation = ", 0),
            0u);
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.max_step_s = -0.5; }),
            "SolverOptions::max_step_s = -0.5: expected a finite value >= 0");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.max_order = 6; }),
            "SolverOptions::max_order = 6: expected 1..5 (the BDF orders SUNDIALS supports)");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.klu_ordering = 3; }),
            "SolverOptions::klu_ordering = 3: expected 0 (AMD), 1 (COLAMD) or 2 (natural)");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.max_steps = 0; }), "SolverOptions::max_steps = 0: expected > 0");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.fixed_step_s = -1e-6; }),
            "SolverOptions::fixed_step_s = -1e-06: expected a finite value >= 0");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.rho_infinity = 1.5; }),
            "SolverOptions::rho_infinity = 1.5: expected a value in [0, 1]");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.atol_multiplier = 0.0; }),
            "SolverOptions::atol_multiplier = 0: expected a finite value > 0");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.newton_tolerance = 0.0; }),
            "SolverOptions::newton_tolerance = 0: expected a value in (0, 1]");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.newton_tolerance = 1.5; }),
            "SolverOptions::newton_tolerance = 1.5: expected a value in (0, 1]");
  EXPECT_EQ(ErrorOf([&](SolverOptions& o) { o.newton_tolerance = nan; }).rfind("SolverOptions::newton_tolerance = ", 0),
            0u);
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.jacobian_max_turn_rad = -0.05; }),
            "SolverOptions::jacobian_max_turn_rad = -0.05: expected a finite value >= 0");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.newton_min_iterations = 0; }),
            "SolverOptions::newton_min_iterations = 0: expected 1..4 (IDA's Newton makes at most 4 iterations an attempt)");
  EXPECT_EQ(ErrorOf([](SolverOptions& o) { o.newton_min_iterations = 5; }),
            "SolverOptions::newton_min_iterations = 5: expected 1..4 (IDA's Newton makes at most 4 iterations an attempt)");
}

TEST(SolverOptions, TheFirstOffendingOptionIsReported) {
  EXPECT_EQ(ErrorOf([](SolverOptions& o) {
              o.rtol = 0.0;
              o.max_order = 9;
            }),
            "SolverOptions::rtol = 0: expected a finite value > 0");
}

}  // namespace
}  // namespace shotdyn
