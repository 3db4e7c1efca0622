// The parameter table (model/parameters.hpp): one row per id, each naming a robot-file field
// whose declaration it agrees with, and setting a parameter in a compiled model exactly as
// compiling the changed spec would.
#include <gtest/gtest.h>

#include <set>

#include "../test_robots.hpp"
#include "model/compile.hpp"
#include "model/parameters.hpp"

namespace sinew {
namespace {
using namespace sinew::testing;

TEST(ParameterTable, EveryIdHasOneRowInOrderAndItsFieldExists) {
  const auto rows = parameter_table();
  std::set<std::string> names;
  for (size_t i = 0; i < rows.size(); ++i) {
    const ParameterRow& r = rows[i];
    SCOPED_TRACE(r.name);
    EXPECT_EQ(static_cast<size_t>(r.id), i) << "rows are in the order of the ids";
    EXPECT_TRUE(names.insert(r.name).second) << "names are distinct";
    for (const char* path : {r.path, r.coulomb_path}) {
      if (!path) continue;
      const std::optional<Field> f = robot_field(path);
      ASSERT_TRUE(f) << path << " is not a field of the robot file";
      // the fit's bounds are a prior inside what the file accepts
      const ParameterBounds b = path == r.coulomb_path && r.coulomb_bounds ? *r.coulomb_bounds : r.bounds;
      EXPECT_LT(b.lo, b.hi);
      EXPECT_TRUE(f->in_range(b.lo) && f->in_range(b.hi)) << path << ": bounds [" << b.lo << ", " << b.hi
                                                          << "] outside the field's range " << f->range_text();
    }
    EXPECT_EQ(parameter_from_name(r.name), r.id);
    EXPECT_EQ(parameter_from_name(r.path), r.id);
  }
  EXPECT_EQ(rows.size(), all_parameters().size());
}

TEST(ParameterTable, FitAcceptsFieldPathsAndShortNames) {
  auto fit = parse_parameter_list("material.youngs_modulus, friction,ground.coulomb_friction");
  EXPECT_FALSE(fit) << "friction and ground.coulomb_friction are one parameter";
  fit = parse_parameter_list("material.youngs_modulus,ground.friction,damping,cables[*].stiffness");
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_EQ(*fit, (std::vector<ModelParameter>{ModelParameter::kYoungsModulus, ModelParameter::kFriction,
                                               ModelParameter::kDamping, ModelParameter::kCableStiffness}));
  const auto bad = parse_parameter_list("material.stiffness");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("youngs_modulus (material.youngs_modulus)"), std::string::npos)
      << bad.error().message;
}

TEST(ParameterTable, UnitsComeFromTheFieldDeclarations) {
  RobotSpec s;
  EXPECT_STREQ(parameter_unit(s, ModelParameter::kYoungsModulus), "Pa");
  EXPECT_STREQ(parameter_unit(s, ModelParameter::kFriction), "1/m");
  EXPECT_STREQ(parameter_unit(s, ModelParameter::kCableStiffness), "N/m");
  s.ground.friction_model = FrictionModel::kCoulomb;
  EXPECT_EQ(parameter_field(s, ModelParameter::kFriction), "ground.coulomb_friction");
  EXPECT_STREQ(parameter_unit(s, ModelParameter::kFriction), "");
  EXPECT_EQ(parameter_bounds(s, ModelParameter::kFriction).hi, 5.0);
}

// set_model_parameter on a compiled model gives what compiling the changed spec gives
TEST(ParameterTable, SettingAModelParameterEqualsCompilingTheChangedSpec) {
  BoxRobot box = make_box_robot();
  box.spec.motor_mass.mass = 0.02;
  box.spec.material.damping = 5.0;
  box.spec.cables[0].stiffness = 1500;
  for (FrictionModel law : {FrictionModel::kPaper, FrictionModel::kCoulomb}) {
    box.spec.ground.friction_model = law;
    auto base = compile_or_die(box.spec, box.mesh);
    ASSERT_TRUE(base);
    for (ModelParameter p : all_parameters()) {
      SCOPED_TRACE(parameter_name(p));
      const double v = 1.37 * parameter_value(box.spec, p);
      EXPECT_DOUBLE_EQ(model_parameter(*base, p), parameter_value(box.spec, p));
      auto expected = compile_or_die(with_parameter(box.spec, p, v), box.mesh);
      ASSERT_TRUE(expected);
      Model set = *base;
      set_model_parameter(set, p, v);
      EXPECT_NEAR(model_parameter(set, p), v, 1e-12 * v);
      EXPECT_NEAR(set.mu, expected->mu, 1e-9 * expected->mu);
      EXPECT_NEAR(set.lambda, expected->lambda, 1e-9 * expected->lambda);
      EXPECT_LT((set.node_mass - expected->node_mass).norm(), 1e-12 * expected->node_mass.norm());
      EXPECT_DOUBLE_EQ(set.total_mass(), expected->total_mass());
      EXPECT_DOUBLE_EQ(set.friction, expected->friction);
      EXPECT_DOUBLE_EQ(set.coulomb_friction, expected->coulomb_friction);
      EXPECT_DOUBLE_EQ(set.damping, expected->damping);
      EXPECT_DOUBLE_EQ(set.contact.stiffness, expected->contact.stiffness);
      EXPECT_DOUBLE_EQ(set.cables[0].spring.stiffness, expected->cables[0].spring.stiffness);
    }
  }
}

}  // namespace
}  // namespace sinew
