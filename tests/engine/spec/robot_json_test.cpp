#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------- helpers

// a spec where every field differs from its default
RobotSpec full_spec() {
  RobotSpec s;
  s.name = "quadruped \"Q\" \u00e9";
  s.description = "line one\nline two";
  s.body.surface_mesh_path = "meshes/body.obj";
  s.body.import_options.unit_scale = 0.001;
  s.body.import_options.up_axis = UpAxis::kZ;
  s.body.tet_options.max_radius_edge_ratio = 1.2;
  s.body.tet_options.max_volume = 1.0 / 3.0 * 1e-7;
  s.body.tet_options.keep_surface = true;
  s.material.youngs_modulus = 123456.789;
  s.material.poisson_ratio = 0.1 + 0.2;  // not exactly representable as written
  s.material.density = 1070.5;
  s.motor_mass.mass = 0.0875;
  s.motor_mass.nodes = {3, 1, 4, 15};
  s.motor_mass.top_band = 0.0025;
  for (int i = 0; i < 3; ++i) {
    CableSpec c;
    c.name = std::string("cable").append(std::to_string(i));
    c.stiffness = 1500.0 + i;
    if (i != 1) c.assembly_length = 0.0421 + i * 1e-17 + 1e-3 * i;
    for (int k = 0; k < 2 + i; ++k) {
      CablePoint p;
      p.triangle = 10 * i + k;
      p.barycentric = {0.2, 0.7, 0.1};  // 0.2 + 0.7 + 0.1 is not exactly 1 in doubles
      if (k == 1) p.barycentric = {1.0 / 3, 1.0 / 3, 1.0 / 3};
      c.points.push_back(p);
    }
    s.cables.push_back(c);
  }
  MotorSpec a, b, c;
  a.name = "left";
  a.cables = {0};
  a.spool_radius = 0.0065;
  a.min_contraction = -0.002;
  a.max_contraction = 0.04;
  a.mirror = 1;
  b = a;
  b.name = "right";
  b.cables = {1};
  b.mirror = 0;
  c.name = "tail";
  c.cables = {2};
  s.motors = {a, b, c};
  s.ground.enabled = false;
  s.ground.friction = 12.5;
  s.ground.stiffness = 3500;
  s.ground.incline_deg = -7.5;
  s.simulation.time_step = 0.01;
  s.simulation.steps = 300;
  s.simulation.gravity = 1.62;
  s.simulation.max_newton_iterations = 50;
  s.simulation.newton_tolerance = 1e-8;
  // three gaits, one per kind of target path, every field away from its default
  GaitSpec walk;
  walk.name = "walk";
  walk.description = "straight \"walk\"\nsecond line";
  walk.timing = {10, 30, 3};
  walk.symmetric = false;
  walk.mode = ControlMode::kTension;
  walk.target.kind = TargetPath::Kind::kLine;
  walk.target.speed = 0.0125;
  walk.target.heading_deg = -12.5;
  walk.incline_deg = 7.25;
  walk.com_weight = 2.5;
  walk.slack_weight = 0.1 + 0.2;
  walk.slack_epsilon = 2e-3;
  walk.initial_value = 0.004;
  walk.initial_keyframes = {{"left", {0.001, 0.002, 1.0 / 3}}, {"tail", {0, -1e-300, 5e-324}}};
  walk.max_tension = 3.5;
  walk.iterations = 25;
  GaitSpec turn = walk;
  turn.name = "turn";
  turn.description.clear();
  turn.target = TargetPath{};
  turn.target.kind = TargetPath::Kind::kArc;
  turn.target.speed = 0.03;
  turn.target.radius = 0.125;
  turn.target.turn_left = true;
  turn.initial_keyframes.clear();
  turn.warm_start = "walk";
  GaitSpec drawn = walk;
  drawn.name = "drawn";
  drawn.mode = ControlMode::kContraction;
  drawn.target = TargetPath{};
  drawn.target.kind = TargetPath::Kind::kPolyline;
  drawn.target.polyline = {{0, 0}, {0.05, 0.01}, {0.1, -1.0 / 3}};
  drawn.warm_start = "turn";
  s.gaits = {{"walk", walk}, {"turn", turn}, {"drawn", drawn}};
  return s;
}

// every field, through the structs' operator== (robot_fields_test.cpp checks that each member is stored)
void expect_same(const RobotSpec& a, const RobotSpec& b) {
  EXPECT_TRUE(a == b) << robot_to_json(a) << "\nis not\n" << robot_to_json(b);
}

// a small valid file: 4 cables, 2 mirrored motors (motor 0 drives a tendon pair)
Json base_json() {
  Json j = Json::parse(R"({
    "format": "sinew-robot",
    "version": 1,
    "name": "test bot",
    "body": {"tet_mesh": "body.mesh"},
    "material": {"youngs_modulus": 30000, "poisson_ratio": 0.35, "density": 48},
    "cables": [],
    "motors": [
      {"name": "m0", "cables": [0, 1], "mirror": 1},
      {"name": "m1", "cables": [2], "mirror": 0}
    ]
  })");
  for (int i = 0; i < 4; ++i) {
    j["cables"].push_back({{"name", std::string("c").append(std::to_string(i))},
                           {"points",
                            {{{"triangle", i}, {"barycentric", {0.25, 0.25, 0.5}}},
                             {{"triangle", i + 1}, {"barycentric", {1, 0, 0}}}}}});
  }
  return j;
}

std::string parse_error(const std::string& text) {
  Result<RobotSpec> r = parse_robot_json(text);
  if (r.ok()) return "<parsed without error>";
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput) << r.error().message;
  return r.error().message;
}

std::string mutate_error(const std::function<void(Json&)>& edit) {
  Json j = base_json();
  edit(j);
  return parse_error(j.dump(2));
}

// a fresh, empty directory per test, removed afterwards
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("sinew_spec_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// ---------------------------------------------------------------- round trip

TEST(RobotJson, BaseFileIsValid) {
  Result<RobotSpec> r = parse_robot_json(base_json().dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cables.size(), 4u);
  EXPECT_EQ(r->motors[0].cables, (std::vector<int>{0, 1}));
  EXPECT_EQ(r->body.tet_mesh_path, "body.mesh");
}

TEST(RobotJson, RoundTripSurfaceBodyEveryField) {
  const RobotSpec s = full_spec();
  ASSERT_TRUE(validate_robot(s).ok()) << validate_robot(s).error().message;
  const std::string text = robot_to_json(s);
  Result<RobotSpec> back = parse_robot_json(text);
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
  expect_same(s, *back);
  // writing again gives the same bytes
  EXPECT_EQ(robot_to_json(*back), text);
}

TEST(RobotJson, RoundTripTetBody) {
  RobotSpec s = full_spec();
  s.body = BodySpec{};
  s.body.tet_mesh_path = "../meshes/body with spaces.mesh";
  s.motors[0].mirror = -1;
  s.motors[1].mirror = -1;
  s.gaits.clear();
  Result<RobotSpec> back = parse_robot_json(robot_to_json(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same(s, *back);
}

TEST(RobotJson, RoundTripAwkwardDoubles) {
  RobotSpec s = full_spec();
  s.material.youngs_modulus = std::nextafter(3.0e4, 1e9);
  s.motor_mass.mass = 5e-324;  // smallest subnormal
  s.ground.incline_deg = -std::nextafter(0.0, 1.0);
  s.ground.friction = std::nextafter(1e9, 0.0);  // just inside the bound (larger values are refused)
  s.cables[0].points[0].barycentric = {0.1, 0.2, 0.7};
  Result<RobotSpec> back = parse_robot_json(robot_to_json(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same(s, *back);
}

TEST(RobotJson, WritesTheDocumentedShape) {
  const std::string text = robot_to_json(full_spec());
  // 2-space indent, keys in the documented order
  EXPECT_EQ(text.rfind("{\n  \"format\": \"sinew-robot\",\n  \"version\": 1,\n  \"name\": ", 0), 0u) << text;
  const Json j = Json::parse(text);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "name", "description", "body", "material",
                                            "motor_mass", "cables", "motors", "ground", "simulation", "gaits"}));
  EXPECT_EQ(j["body"]["surface_mesh"], "meshes/body.obj");
  EXPECT_FALSE(j["body"].contains("tet_mesh"));
  EXPECT_EQ(j["body"]["import"]["up_axis"], "z");
  EXPECT_EQ(j["body"]["tetrahedralize"]["keep_surface"], true);
  EXPECT_EQ(j["material"]["youngs_modulus"], 123456.789);
  EXPECT_EQ(j["cables"][0]["points"][1]["triangle"], 1);
  EXPECT_FALSE(j["cables"][1].contains("assembly_length"));  // absent optional stays absent
  EXPECT_EQ(j["motors"][0]["mirror"], 1);
  EXPECT_TRUE(j["motors"][2]["mirror"].is_null());
  EXPECT_TRUE(j["simulation"]["steps"].is_number_integer());
  EXPECT_FALSE(j.contains("base_dir"));
  EXPECT_EQ(text.back(), '\n');
}

// gaits are typed (spec/gait_spec.hpp): every field is read and written back as it was
TEST(RobotJson, GaitsKeepEveryField) {
  Json j = base_json();
  j["gaits"] = Json::parse(R"({
    "aa": {"description": "a \"quoted\" gait", "prep_steps": 12, "cycle_steps": 40, "keyframes": 2,
           "symmetric": false, "control": "tension",
           "target": {"type": "arc", "speed": 0.0125, "radius": 0.2, "turn": "left"},
           "incline_deg": -3.5, "com_weight": 0.5, "com_height_weight": 0.75, "com_offset": "free", "heading_weight": 0.3, "max_tilt_deg": 45.0, "tilt_weight": 2.5, "slack_weight": 0.25, "slack_epsilon": 0.002,
           "initial_value": 0.5, "initial_keyframes": {"m0": [0.5, 1.25], "m1": [0.0, 2.0]},
           "max_tension": 4.0, "iterations": 7, "warm_start": "zz", "search_seed": 17, "search_generations": 3},
    "zz": {"prep_steps": 24, "cycle_steps": 72, "keyframes": 4, "symmetric": true, "control": "contraction",
           "target": {"type": "polyline", "speed": 0.02, "points": [[0.0, 0.0], [0.05, -0.01], [0.1, 0.02]]},
           "incline_deg": 0.0, "com_weight": 1.0, "com_height_weight": 0.0, "com_offset": "fixed", "heading_weight": 0.0, "max_tilt_deg": 30.0, "tilt_weight": 10.0, "slack_weight": 0.01, "slack_epsilon": 0.001,
           "initial_value": 0.002, "max_tension": 2.0, "iterations": 10, "search_seed": 1, "search_generations": 6}})");
  Result<RobotSpec> r = parse_robot_json(j.dump(4));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->gaits.size(), 2u);
  const GaitSpec& aa = r->gaits.at("aa");
  EXPECT_EQ(aa.name, "aa");
  EXPECT_EQ(aa.description, "a \"quoted\" gait");
  EXPECT_EQ(aa.mode, ControlMode::kTension);
  EXPECT_EQ(aa.target.kind, TargetPath::Kind::kArc);
  EXPECT_TRUE(aa.target.turn_left);
  EXPECT_EQ(aa.initial_keyframes.at("m0"), (std::vector<double>{0.5, 1.25}));
  EXPECT_EQ(aa.warm_start, "zz");
  EXPECT_TRUE(aa.com_offset_free);
  EXPECT_FALSE(r->gaits.at("zz").com_offset_free);
  EXPECT_EQ(r->gaits.at("zz").target.polyline.size(), 3u);
  // written back key for key (empty description, initial_keyframes and warm_start are left out)
  const Json written = Json::parse(robot_to_json(*r));
  EXPECT_EQ(written["gaits"], j["gaits"]);
  Result<RobotSpec> again = parse_robot_json(robot_to_json(*r));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->gaits, r->gaits);
}

TEST(RobotJson, BadGaitsAreNamed) {
  auto gait_error = [](const char* gaits) {
    return mutate_error([&](Json& j) { j["gaits"] = Json::parse(gaits); });
  };
  EXPECT_EQ(gait_error(R"({"walk": {"itrations": 3}})").rfind("gaits.walk.itrations: unknown key (expected one of: ", 0), 0u);
  EXPECT_EQ(gait_error(R"({"walk": {"cycle_steps": "many"}})"), "gaits.walk.cycle_steps: expected an integer, got string");
  EXPECT_EQ(gait_error(R"({"walk": {"cycle_steps": 1}})"), "gaits.walk.cycle_steps: must be in [2, 10000], got 1");
  EXPECT_EQ(gait_error(R"({"walk": {"slack_epsilon": 2}})"), "gaits.walk.slack_epsilon: must be in [0, 1], got 2");
  EXPECT_EQ(gait_error(R"({"walk": {"control": "speed"}})"),
            "gaits.walk.control: expected \"contraction\" or \"tension\", got string \"speed\"");
  EXPECT_EQ(gait_error(R"({"walk": {"target": {"type": "spiral"}}})"),
            "gaits.walk.target.type: expected \"line\", \"arc\" or \"polyline\", got string \"spiral\"");
  EXPECT_EQ(gait_error(R"({"walk": {"target": {"type": "arc", "turn": "up"}}})"),
            "gaits.walk.target.turn: expected \"left\" or \"right\", got string \"up\"");
  EXPECT_EQ(gait_error(R"({"walk": {"com_offset": "loose"}})"),
            "gaits.walk.com_offset: expected \"free\" or \"fixed\", got string \"loose\"");
  EXPECT_EQ(gait_error(R"({"walk": {"target": {"type": "polyline", "points": [[0, 0]]}}})"),
            "gaits.walk.target.points: expected at least two [x, z] points (metres, from the rest COM)");
  EXPECT_EQ(gait_error(R"({"walk": {"keyframes": 2, "initial_keyframes": {"m0": [1, 2, 3]}}})"),
            "gaits.walk.initial_keyframes.m0: expected an array of 2 numbers (one per keyframe)");
  EXPECT_EQ(gait_error(R"({"walk": {"warm_start": "run"}})"), "gaits.walk.warm_start: no gait named \"run\"");
  EXPECT_EQ(gait_error(R"({"walk": 3})"), "gaits.walk: expected an object, got number");
}

TEST(RobotJson, OptionalSectionsTakeDefaults) {
  Json j = base_json();
  j["motors"] = Json::array();
  Result<RobotSpec> r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RobotSpec d;
  EXPECT_EQ(r->version, 1);
  EXPECT_EQ(r->description, "");
  EXPECT_EQ(r->motor_mass.mass, d.motor_mass.mass);
  EXPECT_TRUE(r->motor_mass.nodes.empty());
  EXPECT_EQ(r->motor_mass.top_band, d.motor_mass.top_band);
  EXPECT_EQ(r->cables[0].stiffness, CableSpec{}.stiffness);
  EXPECT_FALSE(r->cables[0].assembly_length.has_value());
  EXPECT_EQ(r->ground.enabled, d.ground.enabled);
  EXPECT_EQ(r->ground.friction, d.ground.friction);
  EXPECT_EQ(r->simulation.time_step, d.simulation.time_step);
  EXPECT_EQ(r->simulation.steps, d.simulation.steps);
  EXPECT_EQ(r->simulation.max_newton_iterations, d.simulation.max_newton_iterations);
  EXPECT_TRUE(r->gaits.empty());
  EXPECT_EQ(r->base_dir, "");

  // optional keys inside a section, null mirror / assembly_length, cable point without barycentric
  j = base_json();
  j["motors"][0]["spool_radius"] = 0.01;
  j["motors"][0]["mirror"] = nullptr;
  j["motors"][1]["mirror"] = nullptr;
  j["cables"][0]["assembly_length"] = nullptr;
  j["cables"][1]["points"][0].erase("barycentric");
  j["simulation"] = {{"steps", 10}};
  j["body"] = {{"surface_mesh", "a.stl"}, {"import", {{"unit_scale", 0.001}}}};
  r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->motors[0].spool_radius, 0.01);
  EXPECT_EQ(r->motors[0].min_contraction, MotorSpec{}.min_contraction);
  EXPECT_EQ(r->motors[0].mirror, -1);
  EXPECT_FALSE(r->cables[0].assembly_length.has_value());
  // "mirror": -1, the value the header documents for none, reads as none too; -2 is refused
  {
    auto m = base_json();
    m["motors"][0]["mirror"] = -1;
    m["motors"][1]["mirror"] = -1;
    auto rm = parse_robot_json(m.dump());
    ASSERT_TRUE(rm.ok()) << rm.error().message;
    EXPECT_EQ(rm->motors[0].mirror, -1);
    m["motors"][0]["mirror"] = -2;
    rm = parse_robot_json(m.dump());
    ASSERT_FALSE(rm.ok());
    EXPECT_NE(rm.error().message.find("motors[0].mirror: must be >= -1, got -2 (a motor index, or -1 (or null) for none)"),
              std::string::npos)
        << rm.error().message;
  }
  EXPECT_EQ(r->cables[1].points[0].barycentric, CablePoint{}.barycentric);
  EXPECT_EQ(r->simulation.steps, 10);
  EXPECT_EQ(r->simulation.time_step, d.simulation.time_step);
  EXPECT_EQ(r->body.import_options.unit_scale, 0.001);
  EXPECT_EQ(r->body.import_options.up_axis, UpAxis::kY);
  EXPECT_EQ(r->body.tet_options.max_radius_edge_ratio, 1.414);
}

TEST(RobotJson, CablePointsByPosition) {
  // a point by position reads and writes back without a triangle
  Json j = base_json();
  j["cables"][0]["points"][1] = {{"position", {0.01, 0.02, -0.003}}};
  auto r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const CablePoint& p = r->cables[0].points[1];
  ASSERT_TRUE(p.position.has_value());
  EXPECT_EQ(*p.position, (std::array<double, 3>{0.01, 0.02, -0.003}));
  EXPECT_EQ(p.triangle, -1);
  const Json back = Json::parse(robot_to_json(*r));
  EXPECT_EQ(back["cables"][0]["points"][1], (Json{{"position", {0.01, 0.02, -0.003}}}));
  EXPECT_TRUE(back["cables"][0]["points"][0].contains("triangle"));
  // both forms at once are refused, and so are a malformed position and an empty point
  EXPECT_EQ(mutate_error([](Json& m) { m["cables"][0]["points"][0]["position"] = {0, 0, 0}; }),
            "cables[0].points[0].triangle: give a point either by its position or by a triangle and barycentric weights, "
            "not both");
  EXPECT_EQ(mutate_error([](Json& m) { m["cables"][0]["points"][0] = {{"position", {0, 0}}}; }),
            "cables[0].points[0].position: expected [x, y, z] in metres, got 2 numbers");
  EXPECT_EQ(mutate_error([](Json& m) { m["cables"][0]["points"][0] = Json::object(); }), "cables[0].points[0].triangle: missing");
}

TEST(RobotJson, AcceptsBarycentricWithinTolerance) {
  Json j = base_json();
  j["cables"][0]["points"][0]["barycentric"] = {1 + 5e-10, -5e-10, 0};
  j["cables"][0]["points"][1]["barycentric"] = {0.5, 0.5, 5e-7};
  Result<RobotSpec> r = parse_robot_json(j.dump());
  EXPECT_TRUE(r.ok()) << r.error().message;
}

TEST(RobotJson, AcceptsIntegralFloatsForIntegers) {
  Json j = base_json();
  j["simulation"] = {{"steps", 12.0}};
  Result<RobotSpec> r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->simulation.steps, 12);
}

// ---------------------------------------------------------------- errors

TEST(RobotJsonErrors, BarycentricSum) {
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][2]["points"][0]["barycentric"] = {0.5, 0.6, 0.6}; }),
            "cables[2].points[0].barycentric: expected 3 numbers summing to 1, got sum 1.7");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][1]["barycentric"] = {0.5, 0.5, 2e-6}; }),
            "cables[0].points[1].barycentric: expected 3 numbers summing to 1, got sum 1.000002");
}

TEST(RobotJsonErrors, BarycentricComponents) {
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][0]["barycentric"] = {1.5, -0.5, 0}; }),
            "cables[0].points[0].barycentric[0]: must be in [0, 1], got 1.5");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][1]["points"][1]["barycentric"] = {0.5, 0.5 + 1e-8, -1e-8}; }),
            "cables[1].points[1].barycentric[2]: must be in [0, 1], got -1e-08");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][0]["barycentric"] = {0.5, 0.5}; }),
            "cables[0].points[0].barycentric: expected 3 numbers summing to 1, got 2 numbers");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][0]["barycentric"] = {0.5, "0.5", 0}; }),
            "cables[0].points[0].barycentric[1]: expected a number, got string");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][0]["barycentric"] = "centroid"; }),
            "cables[0].points[0].barycentric: expected an array, got string");
}

TEST(RobotJsonErrors, PoissonRatio) {
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["poisson_ratio"] = 0.5; }),
            "material.poisson_ratio: must be in (-1, 0.5), got 0.5");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["poisson_ratio"] = -1; }),
            "material.poisson_ratio: must be in (-1, 0.5), got -1");
}

TEST(RobotJsonErrors, MotorCableDoesNotExist) {
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1]["cables"][0] = 9; }),
            "motors[1].cables[0]: cable 9 does not exist (the file has 4 cables)");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["cables"][1] = -1; }),
            "motors[0].cables[1]: cable -1 does not exist (the file has 4 cables)");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["cables"] = Json::array(); }),
            "motors[0].cables: a motor must drive at least one cable");
}

TEST(RobotJsonErrors, CableUsedByTwoMotors) {
  const std::string e = mutate_error([](Json& j) { j["motors"][1]["cables"][0] = 1; });
  EXPECT_EQ(e.rfind("motors[1].cables[0]: cable 1 (\"c1\") is already driven by motors[0] (\"m0\")", 0), 0u) << e;
  const std::string twice = mutate_error([](Json& j) { j["motors"][0]["cables"] = {3, 3}; });
  EXPECT_EQ(twice.rfind("motors[0].cables[1]: cable 3", 0), 0u) << twice;
}

TEST(RobotJsonErrors, MissingRequiredFields) {
  EXPECT_EQ(mutate_error([](Json& j) { j["material"].erase("youngs_modulus"); }), "material.youngs_modulus: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"].erase("density"); }), "material.density: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("material"); }), "material: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("name"); }), "name: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("body"); }), "body: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("cables"); }), "cables: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("motors"); }), "motors: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][3].erase("points"); }), "cables[3].points: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][3].erase("name"); }), "cables[3].name: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][1]["points"][1].erase("triangle"); }),
            "cables[1].points[1].triangle: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1].erase("cables"); }), "motors[1].cables: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("version"); }), "version: missing");
  EXPECT_EQ(mutate_error([](Json& j) { j.erase("format"); }).rfind("format: missing", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["name"] = ""; }), "name: must not be empty");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["name"] = ""; }), "motors[0].name: must not be empty");
}

TEST(RobotJsonErrors, WrongTypes) {
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"time_step", "0.01"}}; }),
            "simulation.time_step: expected a number, got string");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["density"] = true; }),
            "material.density: expected a number, got boolean");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["density"] = nullptr; }),
            "material.density: expected a number, got null");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"steps", 1.5}}; }),
            "simulation.steps: expected an integer, got number 1.5");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"steps", 1e10}}; }),
            "simulation.steps: integer 1e+10 is out of range");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"steps", 4294967296LL}}; }),
            "simulation.steps: integer 4294967296 is out of range");
  EXPECT_EQ(mutate_error([](Json& j) { j["ground"] = {{"enabled", "yes"}}; }),
            "ground.enabled: expected true or false, got string");
  EXPECT_EQ(mutate_error([](Json& j) { j["name"] = 7; }), "name: expected a string, got number");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"] = Json::array(); }), "material: expected an object, got array");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"] = Json::object(); }), "cables: expected an array, got object");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][2] = 5; }), "cables[2]: expected an object, got number");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["mirror"] = "m1"; }),
            "motors[0].mirror: expected an integer, got string");
  EXPECT_EQ(mutate_error([](Json& j) { j["gaits"] = Json::array(); }), "gaits: expected an object, got array");
  EXPECT_EQ(mutate_error([](Json& j) { j["motor_mass"] = {{"nodes", {1, "2"}}}; }),
            "motor_mass.nodes[1]: expected an integer, got string");
}

TEST(RobotJsonErrors, NumbersThatOverflowToInfinity) {
  std::string text = base_json().dump();
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos);
    return s.replace(pos, from.size(), to);
  };
  const std::string e1 = parse_error(replace(text, "\"youngs_modulus\":30000", "\"youngs_modulus\":1e999"));
  EXPECT_EQ(e1.rfind("material.youngs_modulus: must be a finite number", 0), 0u) << e1;
  EXPECT_NE(e1.find("1e999"), std::string::npos) << e1;
  EXPECT_NE(e1.find("line 1, column"), std::string::npos) << e1;
  const std::string e2 = parse_error(replace(text, "\"density\":48", "\"density\":-1e400"));
  EXPECT_EQ(e2.rfind("material.density: must be a finite number", 0), 0u) << e2;
  const std::string e3 = parse_error(replace(text, "[0.25,0.25,0.5]", "[0.25,0.25,1e999]"));
  EXPECT_EQ(e3.rfind("cables[0].points[0].barycentric[2]: must be a finite number", 0), 0u) << e3;
  // NaN literals are not JSON at all
  const std::string e4 = parse_error(replace(text, "\"density\":48", "\"density\":NaN"));
  EXPECT_EQ(e4.rfind("invalid JSON: parse error at line 1, column", 0), 0u) << e4;
}

TEST(RobotJsonErrors, RangeChecks) {
  EXPECT_EQ(mutate_error([](Json& j) { j["motor_mass"] = {{"mass", -0.1}}; }),
            "motor_mass.mass: must be >= 0, got -0.1");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["density"] = -48; }), "material.density: must be > 0, got -48");
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["youngs_modulus"] = 0; }),
            "material.youngs_modulus: must be > 0, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"steps", 0}}; }), "simulation.steps: must be >= 1, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"time_step", 0}}; }),
            "simulation.time_step: must be in (0, 1], got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"time_step", -0.01}}; }),
            "simulation.time_step: must be in (0, 1], got -0.01");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"time_step", 1.5}}; }),
            "simulation.time_step: must be in (0, 1], got 1.5");
  EXPECT_TRUE(parse_robot_json([] {
                Json j = base_json();
                j["simulation"] = {{"time_step", 1}};
                return j.dump();
              }())
                  .ok());
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"max_newton_iterations", 0}}; }),
            "simulation.max_newton_iterations: must be >= 1, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"newton_tolerance", 0}}; }),
            "simulation.newton_tolerance: must be > 0, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][1]["points"][1]["triangle"] = -1; }),
            "cables[1].points[1].triangle: must be >= 0, got -1 (an index into the boundary triangles; or give the point's position)");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][1]["stiffness"] = -5; }), "cables[1].stiffness: must be > 0, got -5");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][1]["assembly_length"] = 0; }),
            "cables[1].assembly_length: must be > 0, got 0");
  EXPECT_EQ(mutate_error([](Json& j) {
              j["motors"][0]["min_contraction"] = 0.02;
              j["motors"][0]["max_contraction"] = 0.01;
            }),
            "motors[0].min_contraction: must be <= max_contraction, got min 0.02 > max 0.01");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1]["spool_radius"] = 0; }),
            "motors[1].spool_radius: must be > 0, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1]["spool_radius"] = -0.005; }),
            "motors[1].spool_radius: must be > 0, got -0.005");
  EXPECT_EQ(mutate_error([](Json& j) { j["motor_mass"] = {{"nodes", {2, -3}}}; }),
            "motor_mass.nodes[1]: must be >= 0, got -3");
  EXPECT_EQ(mutate_error([](Json& j) { j["ground"] = {{"incline_deg", 90}}; }),
            "ground.incline_deg: must be in (-90, 90), got 90");
  EXPECT_EQ(mutate_error([](Json& j) { j["ground"] = {{"friction", -1}}; }), "ground.friction: must be >= 0, got -1");
}

TEST(RobotJsonErrors, Version) {
  EXPECT_EQ(mutate_error([](Json& j) { j["version"] = 3; }),
            "version: this file was written by a newer Sinew (version 3); this build reads version 1");
  // a newer file with keys this build does not know still reports the version first
  EXPECT_EQ(mutate_error([](Json& j) {
              j["version"] = 2;
              j["muscles"] = Json::array();
            }),
            "version: this file was written by a newer Sinew (version 2); this build reads version 1");
  EXPECT_EQ(mutate_error([](Json& j) { j["version"] = 0; }), "version: must be >= 1, got 0");
  EXPECT_EQ(mutate_error([](Json& j) { j["version"] = "1"; }), "version: expected an integer, got string");
}

TEST(RobotJsonErrors, Format) {
  EXPECT_EQ(mutate_error([](Json& j) { j["format"] = "sinew-gait"; }),
            "format: expected \"sinew-robot\", got \"sinew-gait\"");
  EXPECT_EQ(parse_error("[1, 2]"), "(top level): expected a JSON object, got array");
}

TEST(RobotJsonErrors, Mirrors) {
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["mirror"] = 5; }),
            "motors[0].mirror: motor 5 does not exist (the file has 2 motors)");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][0]["mirror"] = -2; }).rfind("motors[0].mirror: ", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) {
              j["motors"][0]["mirror"] = 0;
              j["motors"][1]["mirror"] = nullptr;
            }),
            "motors[0].mirror: a motor cannot mirror itself");
  const std::string e = mutate_error([](Json& j) { j["motors"][1].erase("mirror"); });
  EXPECT_EQ(e.rfind("motors[0].mirror: mirrors must be reciprocal", 0), 0u) << e;
  const std::string e3 = mutate_error([](Json& j) {
    j["motors"].push_back({{"name", "m2"}, {"cables", {3}}, {"mirror", 0}});
  });
  EXPECT_EQ(e3.rfind("motors[2].mirror: mirrors must be reciprocal", 0), 0u) << e3;
}

TEST(RobotJsonErrors, DuplicateNames) {
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][3]["name"] = "c1"; }),
            "cables[3].name: duplicate cable name \"c1\" (also used by cables[1])");
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1]["name"] = "m0"; }),
            "motors[1].name: duplicate motor name \"m0\" (also used by motors[0])");
}

TEST(RobotJsonErrors, CableNeedsTwoPoints) {
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][3]["points"].erase(1); }),
            "cables[3].points: a cable needs at least 2 points, got 1");
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"] = Json::array(); }),
            "cables[0].points: a cable needs at least 2 points, got 0");
}

TEST(RobotJsonErrors, UnknownKeys) {
  const std::string e = mutate_error([](Json& j) { j["cables"][2]["stifness"] = 100; });
  EXPECT_EQ(e.rfind("cables[2].stifness: unknown key", 0), 0u) << e;
  EXPECT_NE(e.find("stiffness"), std::string::npos) << e;  // lists what is allowed
  EXPECT_EQ(mutate_error([](Json& j) { j["colour"] = "red"; }).rfind("colour: unknown key", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["material"]["poisson"] = 0.3; }).rfind("material.poisson: unknown key", 0),
            0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["cables"][0]["points"][1]["bary"] = 1; })
                .rfind("cables[0].points[1].bary: unknown key", 0),
            0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["motors"][1]["radius"] = 1; }).rfind("motors[1].radius: unknown key", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["simulation"] = {{"timestep", 0.01}}; })
                .rfind("simulation.timestep: unknown key", 0),
            0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["ground"] = {{"mu", 1}}; }).rfind("ground.mu: unknown key", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) { j["motor_mass"] = {{"kg", 1}}; }).rfind("motor_mass.kg: unknown key", 0), 0u);
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"import", {{"scale", 2}}}};
            }).rfind("body.import.scale: unknown key", 0),
            0u);
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"tetrahedralize", {{"quality", 2}}}};
            }).rfind("body.tetrahedralize.quality: unknown key", 0),
            0u);
}

TEST(RobotJsonErrors, Body) {
  EXPECT_EQ(mutate_error([](Json& j) { j["body"]["surface_mesh"] = "a.obj"; }),
            "body: expected exactly one of tet_mesh or surface_mesh, got both");
  EXPECT_EQ(mutate_error([](Json& j) { j["body"] = Json::object(); }),
            "body: expected exactly one of tet_mesh or surface_mesh, got neither");
  EXPECT_EQ(mutate_error([](Json& j) { j["body"]["tet_mesh"] = ""; }), "body.tet_mesh: must not be empty");
  EXPECT_EQ(mutate_error([](Json& j) { j["body"]["import"] = Json::object(); }).rfind("body.import: only applies", 0),
            0u);
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"import", {{"up_axis", "w"}}}};
            }),
            "body.import.up_axis: expected \"x\", \"y\", \"z\", \"-x\", \"-y\" or \"-z\", got string \"w\"");
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"import", {{"unit_scale", 0}}}};
            }),
            "body.import.unit_scale: must be >= 1e-09, got 0 (0.001 for files in mm, 1e-06 for files in micrometres)");
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"tetrahedralize", {{"max_radius_edge_ratio", 0.9}}}};
            }),
            "body.tetrahedralize.max_radius_edge_ratio: must be >= 1, got 0.9");
  EXPECT_EQ(mutate_error([](Json& j) {
              j["body"] = {{"surface_mesh", "a.obj"}, {"tetrahedralize", {{"max_volume", -1}}}};
            }),
            "body.tetrahedralize.max_volume: must be >= 0, got -1");
}

TEST(RobotJsonErrors, DuplicateKeys) {
  EXPECT_EQ(parse_error(R"({"format": "sinew-robot", "version": 1, "version": 1})"),
            "version: duplicate key (each key may appear only once; line 1, column 41)");
  std::string text = base_json().dump();
  const std::string from = "{\"triangle\":3,";
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), "{\"triangle\":3,\"triangle\":4,");
  EXPECT_EQ(parse_error(text), "cables[2].points[1].triangle: duplicate key (each key may appear only once; line 1, column " +
                                   std::to_string(pos + from.size() + 1) + ")");
}

TEST(RobotJsonErrors, MalformedJson) {
  const std::string e = parse_error("{\n  \"format\": \"sinew-robot\",\n  \"version\": 1,,\n}");
  EXPECT_EQ(e.rfind("invalid JSON: parse error at line 3, column 16", 0), 0u) << e;
  EXPECT_EQ(parse_error("").rfind("the robot file is empty", 0), 0u);
  EXPECT_EQ(parse_error(" \n\t ").rfind("the robot file is empty", 0), 0u);
  EXPECT_EQ(parse_error("{\"format\": \"sinew-robot\"").rfind("invalid JSON: parse error at line 1", 0), 0u);
}

// ---------------------------------------------------------------- validate_robot on specs built in memory

TEST(ValidateRobot, AcceptsAValidSpecAndRejectsNonFinite) {
  RobotSpec s = full_spec();
  EXPECT_TRUE(validate_robot(s).ok());

  s.material.density = std::numeric_limits<double>::quiet_NaN();
  Status st = validate_robot(s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(st.error().message.rfind("material.density: must be a finite number", 0), 0u) << st.error().message;

  s = full_spec();
  s.cables[1].points[0].barycentric[1] = std::numeric_limits<double>::infinity();
  st = validate_robot(s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind("cables[1].points[0].barycentric[1]: must be a finite number", 0), 0u);

  s = full_spec();
  s.gaits[""] = s.gaits.at("walk");  // a gait without a name
  s.gaits[""].name = "";
  st = validate_robot(s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind("gaits:", 0), 0u);
  s = full_spec();
  s.gaits.at("walk").timing.keyframes = 0;
  EXPECT_FALSE(validate_robot(s).ok());

  s = full_spec();
  s.version = 2;
  EXPECT_FALSE(validate_robot(s).ok());

  s = full_spec();
  s.body.tet_mesh_path = "x.mesh";  // now both
  st = validate_robot(s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "body: expected exactly one of tet_mesh or surface_mesh, got both");
}

// ---------------------------------------------------------------- files

TEST(RobotFiles, LoadSetsBaseDirAndValidates) {
  TempDir dir;
  fs::create_directories(dir.path() / "robots");
  const std::string path = (dir.path() / "robots" / "bot.json").string();
  write_text(path, base_json().dump(2));
  Result<RobotSpec> r = load_robot(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(fs::path(r->base_dir), dir.path() / "robots");
  EXPECT_EQ(r->body.tet_mesh_path, "body.mesh");  // kept as written
  EXPECT_EQ(r->cables.size(), 4u);
}

TEST(RobotFiles, LoadRelativePathInCurrentDir) {
  TempDir dir;
  write_text(dir.file("bot.json"), base_json().dump());
  const fs::path old = fs::current_path();
  fs::current_path(dir.path());
  Result<RobotSpec> r = load_robot("bot.json");
  fs::current_path(old);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->base_dir, ".");
}

TEST(RobotFiles, LoadErrorsNameTheFileAndField) {
  TempDir dir;
  Json j = base_json();
  j["material"]["poisson_ratio"] = 0.5;
  write_text(dir.file("bad.json"), j.dump(2));
  Result<RobotSpec> r = load_robot(dir.file("bad.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(r.error().message, dir.file("bad.json") + ": material.poisson_ratio: must be in (-1, 0.5), got 0.5");

  write_text(dir.file("broken.json"), "{\n  \"format\": \"sinew-robot\",\n  oops\n}");
  r = load_robot(dir.file("broken.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("line 3, column"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.rfind(dir.file("broken.json"), 0), 0u);
}

TEST(RobotFiles, MissingEmptyAndUnreadableFiles) {
  TempDir dir;
  Result<RobotSpec> r = load_robot(dir.file("nope.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_NE(r.error().message.find("nope.json"), std::string::npos);
  EXPECT_NE(r.error().message.find("does not exist"), std::string::npos);

  write_text(dir.file("empty.json"), "");
  r = load_robot(dir.file("empty.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos) << r.error().message;

  write_text(dir.file("blank.json"), "\n\n   \n");
  r = load_robot(dir.file("blank.json"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("empty"), std::string::npos) << r.error().message;

  r = load_robot(dir.path().string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_NE(r.error().message.find("folder"), std::string::npos) << r.error().message;

  if (::geteuid() != 0) {  // root reads files regardless of permissions
    write_text(dir.file("locked.json"), base_json().dump());
    fs::permissions(dir.file("locked.json"), fs::perms::none);
    r = load_robot(dir.file("locked.json"));
    fs::permissions(dir.file("locked.json"), fs::perms::owner_all);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::kIo);
    EXPECT_NE(r.error().message.find("locked.json"), std::string::npos) << r.error().message;
  }
}

TEST(RobotFiles, SaveThenLoadRoundTrips) {
  TempDir dir;
  RobotSpec s = full_spec();
  s.base_dir = "/somewhere/else";  // never saved
  const std::string path = dir.file("saved.json");
  Status st = save_robot(path, s);
  ASSERT_TRUE(st.ok()) << st.error().message;
  Result<std::string> text = read_file(path);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text, robot_to_json(s));
  EXPECT_EQ(text->find("/somewhere/else"), std::string::npos);

  Result<RobotSpec> back = load_robot(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->base_dir, dir.path().string());
  back->base_dir = s.base_dir;
  expect_same(s, *back);

  // overwrite with a changed spec
  s.name = "renamed";
  ASSERT_TRUE(save_robot(path, s).ok());
  back = load_robot(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->name, "renamed");
}

TEST(RobotFiles, SaveRefusesInvalidSpecAndKeepsOriginal) {
  TempDir dir;
  const std::string path = dir.file("keep.json");
  ASSERT_TRUE(save_robot(path, full_spec()).ok());
  const std::string before = *read_file(path);

  RobotSpec bad = full_spec();
  bad.motors[0].spool_radius = -1;
  Status st = save_robot(path, bad);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(st.error().message.find("motors[0].spool_radius"), std::string::npos) << st.error().message;
  EXPECT_EQ(*read_file(path), before);

  st = save_robot(dir.file("never.json"), bad);
  EXPECT_FALSE(st.ok());
  EXPECT_FALSE(fs::exists(dir.file("never.json")));
}

TEST(RobotFiles, SaveIntoMissingFolderFails) {
  TempDir dir;
  Status st = save_robot(dir.file("no/such/folder/bot.json"), full_spec());
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kIo);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

TEST(RobotJson, GroundFrictionModelRoundTripsAndRefusesUnknownLaws) {
  Json j = base_json();
  j["ground"] = Json::parse(R"({"friction_model": "coulomb", "coulomb_friction": 0.45, "coulomb_slip_speed": 2e-5})");
  Result<RobotSpec> r = parse_robot_json(j.dump());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->ground.friction_model, FrictionModel::kCoulomb);
  EXPECT_EQ(r->ground.coulomb_friction, 0.45);
  EXPECT_EQ(r->ground.coulomb_slip_speed, 2e-5);
  Result<RobotSpec> again = parse_robot_json(robot_to_json(*r));
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->ground.friction_model, FrictionModel::kCoulomb);
  EXPECT_EQ(again->ground.coulomb_friction, 0.45);
  // the default is the paper's law
  EXPECT_EQ(RobotSpec{}.ground.friction_model, FrictionModel::kPaper);
  j["ground"] = Json::parse(R"({"friction_model": "stribeck"})");
  Result<RobotSpec> bad = parse_robot_json(j.dump());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("ground.friction_model"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("coulomb"), std::string::npos) << bad.error().message;
  j["ground"] = Json::parse(R"({"friction_model": "coulomb", "coulomb_friction": -1})");
  Result<RobotSpec> negative = parse_robot_json(j.dump());
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.error().message.find("ground.coulomb_friction"), std::string::npos) << negative.error().message;
}

}  // namespace
}  // namespace sinew
