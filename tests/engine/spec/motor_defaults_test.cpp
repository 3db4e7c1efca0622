// A new motor's contraction bounds follow its cable's length, at the paper's robots' ratios.
#include "spec/motor_defaults.hpp"
#include "spec/robot_spec.hpp"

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

namespace sinew {
namespace {

TEST(NewDesign, GetsThePapersFoamGroundAndAssembly) {
  const RobotSpec s = new_design_spec("mine");
  EXPECT_EQ(s.ground.friction, 2000.0);
  EXPECT_EQ(s.ground.stiffness, 2000.0);
  EXPECT_EQ(s.material.youngs_modulus, 3e4);
  EXPECT_NEAR(s.material.density, 151, 1);
  EXPECT_EQ(s.motor_mass.mass, 0.0);  // no motors yet
  ASSERT_TRUE(s.gaits.count("walk"));
  EXPECT_FALSE(s.gaits.at("walk").symmetric);  // no mirror partners yet
  // the paper's assemblies: 44 g for the Tripod's 2 motors, 140 g for the Puppy's 8
  EXPECT_NEAR(paper_assembly_mass(2), 0.044, 1e-12);
  EXPECT_NEAR(paper_assembly_mass(8), 0.140, 1e-12);
}

TEST(NewDesign, TheAssemblyFollowsTheMotorsUnlessSet) {
  RobotSpec s = new_design_spec("mine");
  for (int i = 0; i < 4; ++i) {
    s.motors.push_back(MotorSpec{});
    follow_motor_count(s, i);
  }
  EXPECT_NEAR(s.motor_mass.mass, paper_assembly_mass(4), 1e-12);
  s.motors.pop_back();
  follow_motor_count(s, 4);
  EXPECT_NEAR(s.motor_mass.mass, paper_assembly_mass(3), 1e-12);
  s.motor_mass.mass = 0.2;  // the designer weighed theirs
  s.motors.push_back(MotorSpec{});
  follow_motor_count(s, 3);
  EXPECT_EQ(s.motor_mass.mass, 0.2);
}

}  // namespace
}  // namespace sinew
