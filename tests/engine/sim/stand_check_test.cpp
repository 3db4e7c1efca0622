// The stand check (sim/stand_check.hpp): the Puppy stands; a soft block under a heavy motor
// assembly squashes, and the advised stiffness, once applied, makes it stand; a body whose
// centre of mass hangs beyond its foot tips over (and is not called soft), and the advised
// motor assembly over its foot makes it stand.
#include <gtest/gtest.h>

#include <map>

#include "../test_robots.hpp"
#include "mesh/primitives.hpp"
#include "model/compile.hpp"
#include "sim/stand_check.hpp"

namespace sinew {
namespace {

// two Kuhn-split boxes on one grid, their coincident nodes welded into one body
TetMesh welded(const TetMesh& a, const TetMesh& b) {
  TetMesh m;
  std::map<std::array<long, 3>, int> index;
  std::vector<Eigen::Vector3d> nodes;
  auto id = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key{std::lround(p.x() * 1e6), std::lround(p.y() * 1e6), std::lround(p.z() * 1e6)};
    auto [it, inserted] = index.emplace(key, static_cast<int>(nodes.size()));
    if (inserted) nodes.push_back(p);
    return it->second;
  };
  std::vector<Eigen::Vector4i> tets;
  for (const TetMesh* t : {&a, &b})
    for (int e = 0; e < t->tets.rows(); ++e) {
      Eigen::Vector4i v;
      for (int k = 0; k < 4; ++k) v[k] = id(t->nodes.row(t->tets(e, k)).transpose());
      tets.push_back(v);
    }
  m.nodes.resize(static_cast<Eigen::Index>(nodes.size()), 3);
  for (size_t i = 0; i < nodes.size(); ++i) m.nodes.row(static_cast<Eigen::Index>(i)) = nodes[i].transpose();
  m.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t i = 0; i < tets.size(); ++i) m.tets.row(static_cast<Eigen::Index>(i)) = tets[i].transpose();
  return m;
}

RobotSpec plain_spec(double youngs_modulus) {
  RobotSpec s;
  s.name = "stand";
  s.body.tet_mesh_path = "inline";
  s.material = {youngs_modulus, 0.35, 48.0};
  return s;
}

TEST(StandCheck, ThePuppyStands) {
  auto spec = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  ASSERT_TRUE(spec.ok());
  auto mesh = load_body_mesh(*spec);
  ASSERT_TRUE(mesh.ok());
  auto r = check_stand(*spec, *mesh);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::printf("%s", r->summary().c_str());
  EXPECT_EQ(r->verdict, Stance::kStands) << r->description;
  EXPECT_EQ(r->rest_feet, 4);
  EXPECT_EQ(r->feet.size(), 4u);
  EXPECT_GT(r->support_margin, 0.01);  // its centre of mass is well inside its four feet
  EXPECT_LT(r->tilt_deg, 2);
  EXPECT_EQ(r->cables.size(), 16u);
  for (const auto& c : r->cables) EXPECT_TRUE(c.range_fits) << c.name;
  EXPECT_TRUE(r->advice.empty());
  EXPECT_GT(r->rollout_seconds, 0);
  EXPECT_EQ(r->to_json()["verdict"], "stands");
}

TEST(StandCheck, ASquashedBlockGetsAStiffnessThatWorks) {
  // a 6 x 1.5 x 6 cm slab of 2 kPa foam under 500 g of motors
  const TetMesh mesh = make_box_tets({0.06, 0.015, 0.06}, 4, 2, 4);
  RobotSpec spec = plain_spec(2e3);
  spec.motor_mass.mass = 0.5;
  auto r = check_stand(spec, mesh);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::printf("%s", r->summary().c_str());
  ASSERT_EQ(r->verdict, Stance::kSquashes) << r->description;
  EXPECT_NE(r->description.find("squashes: its centre of mass sank"), std::string::npos);
  EXPECT_LT(r->tilt_deg, 10);
  ASSERT_FALSE(r->advice.empty());
  EXPECT_EQ(r->advice[0].field, "material.youngs_modulus");
  EXPECT_TRUE(r->advice_verified);
  // following it: the robot stands
  auto fixed = apply_stand_advice(spec, r->advice);
  ASSERT_TRUE(fixed.ok()) << fixed.error().message;
  EXPECT_GT(fixed->material.youngs_modulus, 2e3);
  StandCheckOptions no_advice;
  no_advice.advise = false;
  auto again = check_stand(*fixed, mesh, no_advice);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->verdict, Stance::kStands) << again->description;
}

TEST(StandCheck, ABodyOverhangingItsFootTipsAndIsNotCalledSoft) {
  // a 2 x 4 x 2 cm pillar with a 5 cm arm along +x at its top: the centre of mass hangs 3.5 mm
  // beyond the pillar's foot. Stiff (300 kPa), so nothing about it is soft.
  const TetMesh pillar = make_box_tets({0.02, 0.04, 0.02}, 2, 4, 2);
  const TetMesh arm = make_box_tets({0.05, 0.01, 0.02}, 5, 1, 2, Eigen::Vector3d(0.02, 0.03, 0));
  const TetMesh mesh = welded(pillar, arm);
  ASSERT_EQ(mesh.nodes.rows(), 3 * 3 * 5 + 5 * 2 * 3);
  RobotSpec spec = plain_spec(3e5);
  auto r = check_stand(spec, mesh);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::printf("%s", r->summary().c_str());
  ASSERT_TRUE(r->verdict == Stance::kTips || r->verdict == Stance::kFalls) << r->description;
  EXPECT_LT(r->rest_support_margin, 0);
  EXPECT_GT(r->tilt_deg, 10);
  EXPECT_GT(r->com_travel.x(), 0) << "it goes over forward";
  EXPECT_NE(r->description.find("forward (+x)"), std::string::npos) << r->description;
  EXPECT_EQ(r->description.find("soft"), std::string::npos) << r->description;
  EXPECT_EQ(settle_failure_message(*compile_model(spec, mesh).value(), SettleResult{}).find("too soft"), std::string::npos);
  // the advice: the motor assembly over the foot, heavy enough; following it, it stands
  ASSERT_FALSE(r->advice.empty());
  EXPECT_EQ(r->advice[0].field, "motor_mass.nodes");
  EXPECT_TRUE(r->advice_verified) << r->stance_after_advice;
  auto fixed = apply_stand_advice(spec, r->advice);
  ASSERT_TRUE(fixed.ok()) << fixed.error().message;
  EXPECT_GT(fixed->motor_mass.mass, 0);
  for (int n : fixed->motor_mass.nodes) EXPECT_LE(mesh.nodes(n, 0), 0.02 + 1e-9) << "over the pillar";
  StandCheckOptions no_advice;
  no_advice.advise = false;
  auto again = check_stand(*fixed, mesh, no_advice);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->verdict, Stance::kStands) << again->description;
}

TEST(StandCheck, AdviceNamingNoFieldIsRefused) {
  auto robot = testing::make_box_robot();
  auto r = apply_stand_advice(robot.spec, {{"material.hardness", 3.0, "x"}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("not a field of the robot file"), std::string::npos);
  auto bad = apply_stand_advice(robot.spec, {{"material.youngs_modulus", -1.0, "x"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("material.youngs_modulus"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace sinew
