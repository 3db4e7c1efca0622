// The motors' hardware in the robot file: defaults for the paper's hardware
// (motor i on controller 0x80 + i/2, channel 1 + i%2), explicit fields read and
// written back, the robot-level serial section, and errors that name the field.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

using Json = nlohmann::ordered_json;

// three motors, one cable each
Json robot() {
  Json j = Json::parse(R"({"format": "sinew-robot", "version": 1, "name": "hw", "body": {"tet_mesh": "b.mesh"},
    "material": {"youngs_modulus": 30000, "poisson_ratio": 0.35, "density": 48}, "cables": [], "motors": []})");
  for (int i = 0; i < 3; ++i) {
    j["cables"].push_back({{"name", std::string("c").append(std::to_string(i))},
                           {"points", {{{"triangle", i}}, {{"triangle", i + 1}}}}});
    j["motors"].push_back({{"name", std::string("m").append(std::to_string(i))}, {"cables", {i}}});
  }
  return j;
}

std::string error_of(const Json& j) {
  auto r = parse_robot_json(j.dump());
  return r.ok() ? "<parsed>" : r.error().message;
}

TEST(MotorHardware, DefaultsAreThePapersHardware) {
  auto r = parse_robot_json(robot().dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(motor_address(*r, 0), 0x80);
  EXPECT_EQ(motor_channel(*r, 0), 1);
  EXPECT_EQ(motor_address(*r, 1), 0x80);
  EXPECT_EQ(motor_channel(*r, 1), 2);
  EXPECT_EQ(motor_address(*r, 2), 0x81);
  EXPECT_EQ(motor_channel(*r, 2), 1);
  EXPECT_EQ(r->motors[2].hardware.counts_per_revolution, 3576);
  EXPECT_EQ(r->motors[2].hardware.direction, 1);
  EXPECT_EQ(r->serial.baud, 115200);
  EXPECT_DOUBLE_EQ(r->serial.timeout, 0.3);
  // defaults are not written: a file without hardware stays without it
  const Json back = Json::parse(robot_to_json(*r));
  EXPECT_FALSE(back["motors"][0].contains("hardware"));
  EXPECT_FALSE(back.contains("serial"));
}

TEST(MotorHardware, ExplicitFieldsRoundTrip) {
  Json j = robot();
  j["motors"][1]["hardware"] = {{"address", "0x85"}, {"channel", 1}, {"direction", -1}, {"max_speed_rpm", 90}};
  j["motors"][2]["hardware"] = {{"address", 134}, {"counts_per_revolution", 1200.5}};
  j["serial"] = {{"port", "/dev/ttyUSB3"}, {"baud", 460800}, {"timeout", 1.5}};
  auto r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(motor_address(*r, 1), 0x85);
  EXPECT_EQ(motor_channel(*r, 1), 1);
  EXPECT_EQ(r->motors[1].hardware.direction, -1);
  EXPECT_EQ(r->motors[1].hardware.max_speed_rpm, 90);
  EXPECT_EQ(motor_address(*r, 2), 134);
  EXPECT_EQ(motor_channel(*r, 2), 1);  // default for index 2
  EXPECT_EQ(r->motors[2].hardware.counts_per_revolution, 1200.5);
  EXPECT_EQ(r->serial.port, "/dev/ttyUSB3");
  const std::string text = robot_to_json(*r);
  auto again = parse_robot_json(text);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(robot_to_json(*again), text);
  EXPECT_EQ(again->motors[1].hardware, r->motors[1].hardware);
  EXPECT_EQ(motor_address(*again, 2), 134);
  EXPECT_EQ(again->serial, r->serial);
}

TEST(MotorHardware, ErrorsNameTheField) {
  Json j = robot();
  j["motors"][1]["hardware"] = {{"address", 0x90}};
  EXPECT_EQ(error_of(j).rfind("motors[1].hardware.address: RoboClaw packet-serial addresses are 128..135", 0), 0u)
      << error_of(j);
  j["motors"][1]["hardware"] = {{"address", "eighty"}};
  EXPECT_EQ(error_of(j).rfind("motors[1].hardware.address: expected an integer like 128", 0), 0u) << error_of(j);
  j["motors"][1]["hardware"] = {{"channel", 3}};
  EXPECT_EQ(error_of(j), "motors[1].hardware.channel: expected 1 (M1) or 2 (M2), got 3");
  j["motors"][1]["hardware"] = {{"direction", 0}};
  EXPECT_EQ(error_of(j), "motors[1].hardware.direction: expected 1 or -1, got 0");
  j["motors"][1]["hardware"] = {{"counts_per_revolution", -12}};
  EXPECT_EQ(error_of(j), "motors[1].hardware.counts_per_revolution: must be > 0, got -12");
  j["motors"][1]["hardware"] = {{"max_speed_rpm", 0}};
  EXPECT_EQ(error_of(j), "motors[1].hardware.max_speed_rpm: must be > 0, got 0");
  j["motors"][1]["hardware"] = {{"spool", 1}};
  EXPECT_EQ(error_of(j).rfind("motors[1].hardware.spool: unknown key", 0), 0u) << error_of(j);
  // two motors on one channel
  j["motors"][1]["hardware"] = {{"channel", 1}};
  EXPECT_EQ(error_of(j).rfind("motors[1].hardware: controller 128 channel 1 already drives motors[0]", 0), 0u)
      << error_of(j);
  j = robot();
  j["serial"] = {{"baud", 7}};
  EXPECT_EQ(error_of(j).rfind("serial.baud: must be in [1200, 4000000]", 0), 0u) << error_of(j);
  j["serial"] = {{"timeout", 30}};
  EXPECT_EQ(error_of(j).rfind("serial.timeout: must be <= 25.5", 0), 0u) << error_of(j);
  j["serial"] = {{"port", ""}};
  EXPECT_EQ(error_of(j), "serial.port: must not be empty");
  // nine motors by default: the ninth would be at 0x84, fine; seventeen would not be
  j = robot();
  for (int i = 3; i < 17; ++i) {
    j["cables"].push_back({{"name", std::string("c").append(std::to_string(i))}, {"points", {{{"triangle", i}}, {{"triangle", i + 1}}}}});
    j["motors"].push_back({{"name", std::string("m").append(std::to_string(i))}, {"cables", {i}}});
  }
  EXPECT_EQ(error_of(j).rfind("motors[16].hardware.address: RoboClaw packet-serial addresses are 128..135 (0x80..0x87), got 136 (the default", 0), 0u)
      << error_of(j);
}

}  // namespace
}  // namespace sinew
