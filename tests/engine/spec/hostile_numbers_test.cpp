// NaN, infinities and out-of-range numbers in a robot file are refused with the
// field's path; none of them reaches the solver.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

using Json = nlohmann::ordered_json;

std::string tripod_text() {
  auto t = read_file(std::string(SINEW_SOURCE_DIR) + "/robots/tripod.json");
  EXPECT_TRUE(t.ok());
  return t.ok() ? *t : std::string();
}

// the tripod with the value at `pointer` replaced by raw JSON text `value`
std::string with_value(const std::string& pointer, const std::string& value) {
  Json j = Json::parse(tripod_text());
  j[Json::json_pointer(pointer)] = "@@VALUE@@";
  std::string text = j.dump(1);
  text.replace(text.find("\"@@VALUE@@\""), 11, value);
  return text;
}

struct Case {
  const char* pointer;
  const char* value;
  const char* expected;  // in the message: the field path and the reason
};

TEST(HostileNumbers, RobotFileRefusesNonFiniteAndOutOfRangeNumbersByField) {
  ASSERT_TRUE(parse_robot_json(tripod_text()).ok());
  const std::vector<Case> cases = {
      {"/material/youngs_modulus", "1e999", "material.youngs_modulus: must be a finite number"},
      {"/material/youngs_modulus", "-1e999", "material.youngs_modulus: must be a finite number"},
      {"/material/youngs_modulus", "NaN", "invalid JSON"},
      {"/material/youngs_modulus", "Infinity", "invalid JSON"},
      {"/material/youngs_modulus", "1e300", "material.youngs_modulus: must be <= 1e+12"},
      {"/material/youngs_modulus", "0", "material.youngs_modulus: must be > 0"},
      {"/material/poisson_ratio", "0.5", "material.poisson_ratio: must be in (-1, 0.5)"},
      {"/material/density", "1e200", "material.density: must be <= 100000"},
      {"/motor_mass/mass", "1e30", "motor_mass.mass: must be <= 10000"},
      {"/motor_mass/top_band", "1e30", "motor_mass.top_band: must be <= 1000"},
      {"/cables/0/stiffness", "1e300", "cables[0].stiffness: must be <= 1000000000"},
      {"/cables/0/points/0/barycentric/1", "1e308", "cables[0].points[0].barycentric[1]: must be in [0, 1]"},
      {"/cables/0/points/0/triangle", "1e300", "cables[0].points[0].triangle: integer 1e+300 is out of range"},
      {"/cables/0/points/0/triangle", "99999999999999999999", "cables[0].points[0].triangle"},
      {"/motors/0/spool_radius", "1e100", "motors[0].spool_radius: must be <= 10"},
      {"/motors/0/max_contraction", "1e100", "motors[0].max_contraction: must be in [-1000, 1000]"},
      {"/motors/0/min_contraction", "-1e100", "motors[0].min_contraction: must be in [-1000, 1000]"},
      {"/ground/friction", "1e300", "ground.friction: must be <= 1000000000"},
      {"/ground/stiffness", "1e300", "ground.stiffness: must be <= 1e+12"},
      {"/ground/incline_deg", "90", "ground.incline_deg: must be in (-90, 90)"},
      {"/simulation/time_step", "1e-400", "simulation.time_step: must be in (0, 1]"},
      {"/simulation/time_step", "100", "simulation.time_step: must be in (0, 1]"},
      {"/simulation/steps", "2000000000", "simulation.steps: must be <= 1000000"},
      {"/simulation/gravity", "1e10", "simulation.gravity: must be <= 1000"},
      {"/simulation/max_newton_iterations", "2147483647", "simulation.max_newton_iterations: must be <= 1000"},
      {"/simulation/newton_tolerance", "1e300", "simulation.newton_tolerance: must be <= 1"},
  };
  for (const Case& c : cases) {
    const std::string text = with_value(c.pointer, c.value);
    auto r = parse_robot_json(text);
    ASSERT_FALSE(r.ok()) << c.pointer << " = " << c.value << " was accepted";
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos)
        << c.pointer << " = " << c.value << ": " << r.error().message;
  }
}

TEST(HostileNumbers, EditedSpecsAreCheckedToo) {
  // the editor validates specs it built in memory, where NaN is possible
  auto spec = parse_robot_json(tripod_text());
  ASSERT_TRUE(spec.ok());
  RobotSpec s = *spec;
  s.material.youngs_modulus = std::numeric_limits<double>::quiet_NaN();
  auto v = validate_robot(s);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("material.youngs_modulus: must be a finite number"), std::string::npos);
  s = *spec;
  s.cables[0].points[0].barycentric[0] = std::numeric_limits<double>::infinity();
  v = validate_robot(s);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("cables[0].points[0].barycentric[0]: must be a finite number"), std::string::npos);
  s = *spec;
  s.simulation.gravity = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(validate_robot(s).ok());
}

}  // namespace
}  // namespace sinew
