// A new motor's contraction bounds follow its cable's length, at the paper's robots' ratios.
#include "spec/motor_defaults.hpp"

#include <gtest/gtest.h>

namespace sinew {
namespace {

TEST(MotorDefaults, ThePapersCablesGetThePapersBounds) {
  const ContractionBounds b = contraction_bounds_for_cable(0.060);  // the Tripod's cables
  EXPECT_DOUBLE_EQ(b.max, 0.030);  // as robots/tripod.json has it
  EXPECT_DOUBLE_EQ(b.min, -0.006);
}

TEST(MotorDefaults, ASmallDesignsCableIsNeverAskedToShortenPastItsLength) {
  const double L = 0.0129;  // a leg cable of the editor's 12 cm quadruped
  const ContractionBounds b = contraction_bounds_for_cable(L);
  EXPECT_NEAR(b.max, 0.5 * L, 1e-4);
  EXPECT_LT(b.max, L);
  EXPECT_NEAR(b.min, -0.1 * L, 1e-4);
  EXPECT_GT(contraction_bounds_for_cable(0).max, 0);  // a cable with one point still gets a range
}

}  // namespace
}  // namespace sinew
