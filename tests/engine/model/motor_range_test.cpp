// compile refuses a motor that would pull in more cable than there is, and says what to set.
#include <gtest/gtest.h>

#include "../test_robots.hpp"

namespace sinew {
namespace {

TEST(Compile, RefusesAMotorRangeLongerThanItsCable) {
  auto box = testing::make_box_robot({0.02, 0.01, 0.01}, 4, 2, 2);  // a 16 mm cable (0.8 of the length)
  box.spec.motors[0].max_contraction = 0.030;                        // the old fixed default
  auto m = compile_model(box.spec, box.mesh);
  ASSERT_FALSE(m.ok());
  const std::string& e = m.error().message;
  EXPECT_NE(e.find("motors[0] (\"m0\")"), std::string::npos) << e;
  EXPECT_NE(e.find("30.0 mm"), std::string::npos) << e;
  EXPECT_NE(e.find("\"side\" is long (16.0 mm"), std::string::npos) << e;
  EXPECT_NE(e.find("8.0 mm here"), std::string::npos) << e;  // half the cable: what to set
  box.spec.motors[0].max_contraction = 0.008;
  EXPECT_TRUE(compile_model(box.spec, box.mesh).ok());
}

}  // namespace
}  // namespace sinew
