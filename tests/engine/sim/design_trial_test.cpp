// A new design from a surface (sim/design_trial.hpp), on designs of the zoo nobody tuned
// (mesh/zoo.hpp): placed at 13 cm, meshed, rigged and checked at the paper's 30 kPa foam.
// The stand check's goal: a design that stands is called so; one that tips is never called
// "squashes" (too soft); advice, when given, makes it stand the first time it is applied
// (the check may try a few rounds before it gives it).
#include <gtest/gtest.h>

#include "mesh/zoo.hpp"
#include "sim/design_trial.hpp"

namespace sinew {
namespace {

DesignTrial trial(const std::string& name, int max_nodes) {
  static const std::vector<ZooDesign> zoo = zoo_designs();
  const ZooDesign* z = find_zoo_design(zoo, name);
  EXPECT_NE(z, nullptr) << name;
  if (!z) return {};
  DesignTrialOptions o;
  o.max_nodes = max_nodes;
  Result<DesignTrial> t = try_design(name, zoo_surface(*z), o);
  EXPECT_TRUE(t.ok()) << (t ? "" : t.error().message);
  return t ? *t : DesignTrial{};
}

// the goal, for any design
void expect_goal(const DesignTrial& t) {
  const StandReport& c = t.check;
  SCOPED_TRACE(t.name + ": " + c.description);
  if (c.verdict == Stance::kSquashes) {
    EXPECT_LT(c.max_tilt_deg, 10.0) << "a body that tipped was called too soft";
  }
  if (c.verdict == Stance::kStands) {
    EXPECT_TRUE(c.advice.empty());
    return;
  }
  ASSERT_FALSE(c.advice.empty()) << "no advice for a design that does not stand";
  EXPECT_TRUE(c.advice_verified) << c.stance_after_advice;
  EXPECT_GE(c.advice_rounds, 1);
  ASSERT_TRUE(t.advice_applied);
  EXPECT_EQ(t.verdict_after, Stance::kStands) << t.after_description;
}

TEST(DesignTrial, AShortQuadrupedIsMeshedRiggedOnFourLegsAndStands) {
  const DesignTrial t = trial("quadruped-short", 400);
  EXPECT_FALSE(t.repaired);  // the zoo's surfaces are clean solids
  EXPECT_GT(t.nodes, 200);
  EXPECT_LE(t.nodes, 400);
  // fitted to 13 cm: its longest horizontal extent
  const Eigen::Vector3d extent = t.mesh.nodes.colwise().maxCoeff() - t.mesh.nodes.colwise().minCoeff();
  EXPECT_NEAR(std::max(extent.x(), extent.z()), 0.13, 0.002);
  EXPECT_NEAR(t.mesh.nodes.col(1).minCoeff(), 0.0, 1e-9);
  EXPECT_EQ(t.legs, 4) << t.rig.summary();
  EXPECT_EQ(t.cables, 8);
  EXPECT_EQ(t.check.verdict, Stance::kStands) << t.check.description;
  expect_goal(t);
}

TEST(DesignTrial, ABigHeadAheadOfItsLegsGetsAdviceThatWorksAtTheFirstTry) {
  const DesignTrial t = trial("quadruped-big-head", 400);
  EXPECT_EQ(t.legs, 4) << t.rig.summary();
  expect_goal(t);
}

TEST(DesignTrial, ABipedOnWideFeetMeetsTheGoal) {
  const DesignTrial t = trial("biped", 400);
  EXPECT_EQ(t.legs, 2) << t.rig.summary();
  expect_goal(t);
}

}  // namespace
}  // namespace sinew
