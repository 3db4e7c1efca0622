// Tests generated from the robot file's field lists (spec/robot_spec.hpp, spec/gait_spec.hpp):
// every struct lists every member, every field set away from its default survives a
// write and a read, and every field given a value out of its range is refused by name, by
// the reader and by validate_robot alike. Deleting a field's line, or adding a member
// without one, fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "spec/robot_reference.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

// members a struct holds but does not store, each for a reason
TEST(RobotFields, EveryMemberIsListedOrNamedAsNotStored) {
  EXPECT_EQ(member_count<BodySpec>(), field_count<BodySpec>());
  EXPECT_EQ(member_count<MaterialSpec>(), field_count<MaterialSpec>());
  EXPECT_EQ(member_count<MarkerSpec>(), field_count<MarkerSpec>());
  EXPECT_EQ(member_count<MotorMassSpec>(), field_count<MotorMassSpec>());
  EXPECT_EQ(member_count<CablePoint>(), field_count<CablePoint>());
  EXPECT_EQ(member_count<CableSpec>(), field_count<CableSpec>());
  EXPECT_EQ(member_count<MotorHardwareSpec>(), field_count<MotorHardwareSpec>());
  EXPECT_EQ(member_count<MotorSpec>(), field_count<MotorSpec>());
  EXPECT_EQ(member_count<SerialSpec>(), field_count<SerialSpec>());
  EXPECT_EQ(member_count<GroundSpec>(), field_count<GroundSpec>());
  EXPECT_EQ(member_count<SimulationSpec>(), field_count<SimulationSpec>());
  EXPECT_EQ(member_count<TargetPath>(), field_count<TargetPath>());
  // version is read before the fields (a newer file is refused by its version first); base_dir is where it was loaded from
  EXPECT_EQ(member_count<RobotSpec>(), field_count<RobotSpec>() + 2);
  // name is the gait's key in "gaits"; timing's three members are stored flat
  EXPECT_EQ(member_count<GaitSpec>(), field_count<GaitSpec>() - 3 + 1 + 1);
  EXPECT_EQ(member_count<GaitTiming>(), 3);
  // the import and meshing options a robot file keeps: the rest (fit_length, on_ground,
  // limits, isolation, cancel; min_dihedral_deg, max_nodes) are the importing caller's
  EXPECT_EQ(member_count<ImportOptions>(), field_count<ImportOptions>() + 7);
  EXPECT_EQ(member_count<TetrahedralizeOptions>(), field_count<TetrahedralizeOptions>() + 6);
}

// a valid spec with one of every kind of thing: a surface body, a spare cable (so a motor can
// take one more), mirrored motors, markers, motor nodes, and a gait per kind of target path
RobotSpec every_kind_spec() {
  RobotSpec s;
  s.name = "every kind";
  s.description = "a test";
  s.body.surface_mesh_path = "meshes/body.obj";
  s.motor_mass.nodes = {3, 1};
  s.markers = {{"head", {0.01, 0.02, 0.03}}, {"tail", {-0.01, 0.02, 0.0}}};
  for (int i = 0; i < 4; ++i) {
    CableSpec c;
    c.name = std::string("c").append(std::to_string(i));  // not "c" + ...: GCC 12 warns (-Wrestrict, a false positive)
    if (i == 0) c.assembly_length = 0.05;
    CablePoint a, b;
    a.triangle = i;
    a.barycentric = {0.2, 0.5, 0.3};
    b.triangle = i + 1;
    b.barycentric = {1, 0, 0};
    if (i == 3) b = cable_point_at(0.01, -0.02, 0.03);  // the other form of a point: by position
    c.points = {a, b};
    s.cables.push_back(c);
  }
  for (int i = 0; i < 3; ++i) {
    MotorSpec m;
    m.name = std::string("m").append(std::to_string(i));
    m.cables = {i};
    m.mirror = i == 0 ? 1 : (i == 1 ? 0 : -1);
    s.motors.push_back(m);
  }
  GaitSpec walk;
  walk.name = "walk";
  walk.description = "straight";
  walk.initial_keyframes = {{"m0", {0.001, 0.002, 0.003, 0.004}}};
  GaitSpec turn;
  turn.name = "turn";
  turn.target.kind = TargetPath::Kind::kArc;
  turn.warm_start = "walk";
  GaitSpec drawn;
  drawn.name = "drawn";
  drawn.target.kind = TargetPath::Kind::kPolyline;
  drawn.target.polyline = {{0, 0}, {0.05, 0.01}};
  s.gaits = {{"walk", walk}, {"turn", turn}, {"drawn", drawn}};
  return s;
}

// the leaf at `path` in `s`, changed by `change(field, member)` (returns false when it has no change to make)
template <class Change>
bool change_leaf(RobotSpec& s, const std::string& path, Change&& change) {
  bool changed = false;
  for_each_leaf(s, "", [&](const std::string& p, const Field& f, auto& member) {
    if (p == path) changed = change(f, member);
  });
  return changed;
}

std::vector<std::string> leaf_paths(RobotSpec& s) {
  std::vector<std::string> out;
  for_each_leaf(s, "", [&](const std::string& p, const Field&, const auto&) { out.push_back(p); });
  return out;
}

// values to try in place of `v`, in order: nearby ones first, then the range's inside
std::vector<double> candidates(const Field& f, double v) {
  std::vector<double> c = {v + 0.1, v - 0.1, v + 1, v - 1, -v, v * 1.5, v * 0.5};
  if (f.has_low() && f.has_high()) c.push_back(0.5 * (f.lo + f.hi));
  if (f.has_low()) c.push_back(f.lo + 1e-3);
  if (f.has_high()) c.push_back(f.hi - 1e-3);
  std::vector<double> out;
  for (double x : c)
    if (x != v && f.in_range(x)) out.push_back(x);
  return out;
}

// every way `member` can be set away from its value, each applied by `apply` until one validates
template <class T, class Try>
void each_change(const Field& f, const T& member, Try&& attempt) {
  if constexpr (std::is_same_v<T, double>) {
    for (double x : candidates(f, member)) attempt([x](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, double>) m = x; });
  } else if constexpr (std::is_same_v<T, int>) {
    for (double x : candidates(f, member))
      if (x == std::floor(x)) attempt([x](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, int>) m = static_cast<int>(x); });
    if (f.has_none && member != f.none_value)
      attempt([&f](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, int>) m = static_cast<int>(f.none_value); });
  } else if constexpr (std::is_same_v<T, bool>) {
    attempt([](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, bool>) m = !m; });
  } else if constexpr (std::is_same_v<T, std::string>) {
    for (const char* suffix : {"x", ""})
      attempt([suffix](const Field&, auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::string>) {
          if (*suffix) m.append(suffix);
          else m.clear();
        }
      });
  } else if constexpr (WordEnum<T>) {
    for (const auto& w : enum_words(T{}))
      if (w.value != member)
        attempt([w](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m = w.value; });
  } else if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<int>>) {
    using V = typename T::value_type;
    for (double x : member ? candidates(f, static_cast<double>(*member)) : std::vector<double>{1, 2, 135, 0.05})
      attempt([x](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m = static_cast<V>(x); });
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    attempt([](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m[0] += 0.001; });
  } else if constexpr (archive_detail::is_optional<T>::value && WordEnum<typename T::value_type>) {
    for (const auto& w : enum_words(typename T::value_type{}))
      if (!member || w.value != *member)
        attempt([w](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m = w.value; });
  } else if constexpr (std::is_same_v<T, std::optional<std::array<double, 3>>>) {
    attempt([&member](const Field&, auto& m) {
      if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) {
        if (member) (*m)[0] += 0.001;
        else m = std::array<double, 3>{0.01, 0.02, 0.03};
      }
    });
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    for (int x : {3, 7, 9})
      attempt([x](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m.push_back(x); });
  } else if constexpr (std::is_same_v<T, std::vector<Eigen::Vector2d>>) {
    attempt([](const Field&, auto& m) { if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m.emplace_back(0.1, 0.2); });
  } else if constexpr (std::is_same_v<T, std::map<std::string, std::vector<double>>>) {
    attempt([](const Field&, auto& m) {
      if constexpr (std::is_same_v<std::decay_t<decltype(m)>, T>) m["m1"] = {0.004, 0.003, 0.002, 0.001};
    });
  } else {
    ADD_FAILURE() << f.key << ": the generated test has no way to change this type; add one";
  }
}

// fields that relate to others, so no change of them alone is valid (validate_robot's cross checks)
const std::set<std::string> kCrossChecked = {
    "body.tet_mesh",  // a surface body cannot also name a tet mesh
    "cables[0].points[0].barycentric", "cables[0].points[1].barycentric", "cables[1].points[0].barycentric",
    "cables[1].points[1].barycentric", "cables[2].points[0].barycentric", "cables[2].points[1].barycentric",
    "cables[3].points[0].barycentric",  // weights sum to 1 (cables[3].points[1] is given by position)
    "motors[0].mirror", "motors[1].mirror", "motors[2].mirror",            // mirrors are reciprocal
    "gaits.walk.keyframes",                              // its initial_keyframes hold one value per keyframe
    "gaits.walk.warm_start", "gaits.drawn.warm_start",   // names another gait
};

TEST(RobotFields, EveryFieldAwayFromItsDefaultRoundTrips) {
  RobotSpec base = every_kind_spec();
  ASSERT_TRUE(validate_robot(base).ok()) << validate_robot(base).error().message;
  const std::vector<std::string> paths = leaf_paths(base);
  EXPECT_GT(paths.size(), 150u);  // 40 fields in the sections, 21 a gait, 6 a motor, ...
  std::set<std::string> unchangeable;
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    bool done = false;
    for_each_leaf(base, "", [&](const std::string& p, const Field& f, const auto& member) {
      if (p != path || done) return;
      each_change(f, member, [&](auto&& set) {
        if (done) return;
        RobotSpec s = base;
        change_leaf(s, path, [&](const Field& g, auto& m) {
          set(g, m);
          return true;
        });
        if (s == base || !validate_robot(s).ok()) return;
        done = true;
        const std::string text = robot_to_json(s);
        Result<RobotSpec> back = parse_robot_json(text);
        ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
        EXPECT_FALSE(*back == base) << "the change was not written:\n" << text;
        // a target's kind decides which of its fields are stored: the old kind's stay behind in memory
        if (!path.ends_with("target.type")) {
          EXPECT_TRUE(*back == s) << "the field does not survive a write and a read:\n" << text;
        }
        EXPECT_EQ(robot_to_json(*back), text);
      });
    });
    if (!done) unchangeable.insert(path);
  }
  EXPECT_EQ(unchangeable, kCrossChecked);
}

// a value just outside the field's range, or nothing when it has none
std::optional<double> outside(const Field& f, bool low) {
  if (low && f.has_low()) {
    double x = f.lo_open ? f.lo : f.lo - std::max(1.0, std::abs(f.lo));
    if (f.has_none && x == f.none_value) x -= 1;
    return x;
  }
  if (!low && f.has_high()) return f.hi_open ? f.hi : f.hi + std::max(1.0, std::abs(f.hi));
  return std::nullopt;
}

TEST(RobotFields, EveryFieldOutOfItsRangeIsRefusedByName) {
  RobotSpec base = every_kind_spec();
  int tried = 0;
  for (const std::string& path : leaf_paths(base)) {
    for (bool low : {true, false}) {
      std::optional<double> bad;
      std::string where = path;
      RobotSpec s = base;
      change_leaf(s, path, [&](const Field& f, auto& m) {
        using T = std::decay_t<decltype(m)>;
        bad = outside(f, low);
        if (!bad) return false;
        if constexpr (std::is_same_v<T, double>) m = *bad;
        else if constexpr (std::is_same_v<T, int>) m = static_cast<int>(std::clamp(*bad, -2e9, 2e9));
        else if constexpr (std::is_same_v<T, std::optional<double>>) m = *bad;
        else if constexpr (std::is_same_v<T, std::array<double, 3>>) { m[1] = *bad; where += "[1]"; }
        else if constexpr (std::is_same_v<T, std::optional<std::array<double, 3>>>) { m = std::array<double, 3>{0, *bad, 0}; where += "[1]"; }
        else if constexpr (std::is_same_v<T, std::vector<int>>) { m.at(0) = static_cast<int>(*bad); where += "[0]"; }
        else if constexpr (std::is_same_v<T, std::vector<Eigen::Vector2d>>) { m.at(0).x() = *bad; where += "[0]"; }
        else ADD_FAILURE() << path << ": a range on a type the generated test cannot set";
        return true;
      });
      if (!bad) continue;
      ++tried;
      SCOPED_TRACE(where + " = " + format_number(*bad));
      const Status st = validate_robot(s);
      ASSERT_FALSE(st.ok());
      EXPECT_EQ(st.error().message.rfind(where + ": ", 0), 0u) << st.error().message;
      Result<RobotSpec> r = parse_robot_json(robot_to_json(s));
      ASSERT_FALSE(r.ok());
      EXPECT_EQ(r.error().message.rfind(where + ": ", 0), 0u) << r.error().message;
    }
  }
  EXPECT_GT(tried, 100);
}

TEST(RobotFields, UnknownAndDuplicateKeysAreRefusedEverywhere) {
  RobotSpec base = every_kind_spec();
  const Json j = Json::parse(robot_to_json(base));
  // every object of the file refuses a key it does not list
  std::vector<Json::json_pointer> objects;
  std::function<void(const Json&, const Json::json_pointer&)> walk = [&](const Json& v, const Json::json_pointer& p) {
    if (v.is_object()) {
      objects.push_back(p);
      for (const auto& item : v.items()) walk(item.value(), p / item.key());
    } else if (v.is_array()) {
      for (size_t i = 0; i < v.size(); ++i) walk(v[i], p / i);
    }
  };
  walk(j, Json::json_pointer());
  EXPECT_GT(objects.size(), 20u);
  for (const auto& p : objects) {
    Json k = j;
    // gaits and initial_keyframes are maps: any key is a name there
    const std::string s = p.to_string();
    if (s == "/gaits" || s.ends_with("/initial_keyframes")) continue;
    k[p]["zz_unknown"] = 1;
    Result<RobotSpec> r = parse_robot_json(k.dump());
    ASSERT_FALSE(r.ok()) << s;
    EXPECT_NE(r.error().message.find("zz_unknown: unknown key"), std::string::npos) << s << ": " << r.error().message;
  }
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// docs/robot-file.md is generated from the field lists; regenerate it with
// `build/app/sinew --headless reference --out docs/robot-file.md` when a field changes
TEST(RobotFields, TheShippedReferenceIsWhatTheFieldListsSay) {
  Result<std::string> shipped = read_file(std::string(SINEW_SOURCE_DIR) + "/docs/robot-file.md");
  ASSERT_TRUE(shipped.ok()) << shipped.error().message;
  EXPECT_TRUE(*shipped == robot_file_reference())
      << "docs/robot-file.md is out of date: run build/app/sinew --headless reference --out docs/robot-file.md";
  // every stored leaf appears in it
  RobotSpec probe = every_kind_spec();
  for_each_leaf(probe, "", [&](const std::string& path, const Field& f, const auto&) {
    const bool top = path == f.key;
    std::string quoted(top ? "`" : ".");
    quoted.append(f.key).append("`");
    EXPECT_NE(shipped->find(quoted), std::string::npos) << path;
  });
}

}  // namespace
}  // namespace sinew
