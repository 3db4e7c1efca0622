// The editor's document: every edit is undoable (slider drags merge into one
// step), the revision moves on every change, saving writes the tet mesh beside
// the robot and reads back equal, and gait settings that would not read back
// are refused.
#include "ui/document.hpp"

#include <filesystem>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "mesh/primitives.hpp"
#include "spec/motor_defaults.hpp"

namespace sinew::ui {
namespace {

namespace fs = std::filesystem;

std::string shipped(const char* name) { return std::string(SINEW_SOURCE_DIR) + "/robots/" + name + ".json"; }

TEST(Document, EditsUndoAndRedoAndMoveTheRevision) {
  auto d = Document::open(shipped("tripod"));
  ASSERT_TRUE(d.ok()) << d.error().message;
  const double e0 = d->spec().material.youngs_modulus;
  const auto r0 = d->revision();
  EXPECT_FALSE(d->dirty());
  // a drag: many changes with one label, one undo step
  for (int i = 1; i <= 5; ++i) d->edit("Young's modulus", [&](RobotSpec& s) { s.material.youngs_modulus = e0 + i; });
  d->edit("Density", [](RobotSpec& s) { s.material.density = 100; }, 0);
  EXPECT_GT(d->revision(), r0);
  EXPECT_TRUE(d->dirty());
  EXPECT_EQ(d->undo_label(), "Density");
  d->undo();
  EXPECT_NE(d->spec().material.density, 100);
  EXPECT_EQ(d->spec().material.youngs_modulus, e0 + 5);
  d->undo();
  EXPECT_EQ(d->spec().material.youngs_modulus, e0) << "the five drag changes are one undo step";
  EXPECT_FALSE(d->can_undo());
  d->redo();
  d->redo();
  EXPECT_EQ(d->spec().material.density, 100);
  EXPECT_FALSE(d->can_redo());
  // a new edit after undo drops the redo history
  d->undo();
  d->edit("Friction", [](RobotSpec& s) { s.ground.friction = 1; }, 0);
  EXPECT_FALSE(d->can_redo());
}

TEST(Document, SavingElsewhereWritesTheMeshBesideItAndReadsBackEqual) {
  const fs::path dir = fs::temp_directory_path() / ("sinew_doc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto d = Document::open(shipped("tripod"));
  ASSERT_TRUE(d.ok());
  d->edit("Rename", [](RobotSpec& s) { s.name = "tripod copy"; }, 0);
  const std::string path = (dir / "copy.json").string();
  ASSERT_TRUE(d->save(path).ok());
  EXPECT_FALSE(d->dirty());
  EXPECT_TRUE(fs::exists(dir / "copy.mesh"));
  auto back = Document::open(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->spec().name, "tripod copy");
  EXPECT_EQ(back->spec().cables.size(), d->spec().cables.size());
  EXPECT_EQ(back->mesh()->tets.nodes, d->mesh()->tets.nodes);
  EXPECT_EQ(back->mesh()->surface, d->mesh()->surface) << "cables refer to boundary triangles by index";
  // a failed save (no such folder) keeps the document as it was
  d->edit("Rename", [](RobotSpec& s) { s.name = "again"; }, 0);
  EXPECT_FALSE(d->save((dir / "missing" / "x.json").string()).ok());
  EXPECT_TRUE(d->dirty());
  EXPECT_EQ(d->path(), path);
  fs::remove_all(dir);
}

TEST(Document, AMeshMadeInTheEditorIsSavedWithTheDesign) {
  const fs::path dir = fs::temp_directory_path() / ("sinew_doc_mesh_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Document d = Document::blank("block");
  d.set_mesh(make_body_mesh(make_box_tets({0.04, 0.02, 0.02}, 4, 2, 2, Eigen::Vector3d::Zero()), std::nullopt, false), "Tetrahedralize");
  EXPECT_TRUE(d.can_undo());
  const std::string path = (dir / "block.json").string();
  ASSERT_TRUE(d.save(path).ok());
  auto back = Document::open(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->mesh()->tets.tets.rows(), d.mesh()->tets.tets.rows());
  fs::remove_all(dir);
}

TEST(Document, NewAdoptsThePapersDefaultsAndItsAssemblyFollowsTheMotors) {
  Document d = Document::blank("untitled");
  EXPECT_TRUE(d.new_design()) << "the motors panel's follow rule is on for a design made by New";
  EXPECT_FALSE(d.dirty());
  const RobotSpec paper = new_design_spec("untitled");
  EXPECT_EQ(d.spec(), paper) << "as 'sinew --headless mesh --out X.json' makes it";
  EXPECT_EQ(d.spec().material.density, 151.0);
  EXPECT_EQ(d.spec().material.youngs_modulus, 3.0e4);
  EXPECT_EQ(d.spec().ground.friction, 2000.0);
  EXPECT_EQ(d.spec().ground.stiffness, 2000.0);
  EXPECT_TRUE(d.gaits().count("walk"));
  // the motors panel's rule: the paper's 12 g + 16 g a motor, until the designer sets it
  for (int n = 0; n < 2; ++n)
    d.edit("New motor", [&](RobotSpec& s) {
      s.motors.push_back(MotorSpec{});
      s.motors.back().name = std::string(n == 0 ? "front" : "back");
      follow_motor_count(s, n);
    }, 0);
  EXPECT_NEAR(d.spec().motor_mass.mass, 0.044, 1e-12) << "the Tripod's two motors weigh 44 g";
  d.edit("Assembly mass", [](RobotSpec& s) { s.motor_mass.mass = 0.030; }, 0);
  d.edit("New motor", [&](RobotSpec& s) {
    s.motors.push_back(MotorSpec{});
    follow_motor_count(s, 2);
  }, 0);
  EXPECT_NEAR(d.spec().motor_mass.mass, 0.030, 1e-12) << "the designer's mass stays";
  // an opened robot is not a new design
  auto tripod = Document::open(shipped("tripod"));
  ASSERT_TRUE(tripod.ok());
  EXPECT_FALSE(tripod->new_design());
}

// a small result for the Tripod's two motors, as the optimizer would write it
ResultRecord tripod_result() {
  ResultRecord r;
  r.robot_name = "tripod";
  r.gait_name = "walk";
  GaitSettings g;
  g.name = "walk";
  r.gait = g;
  r.dt = 0.01;
  r.motor_names = {"front", "back"};
  r.controls = Eigen::MatrixXd::Constant(4, 2, 0.002);
  r.controls_post = r.controls;
  r.z = Eigen::VectorXd::Constant(8, 0.002);
  r.keyframes = Eigen::MatrixXd::Constant(2, 4, 0.002);
  r.speed_body_lengths_per_min = 1.5;
  r.body_length = 0.13;
  r.verdict = "walks at 3.3 mm/s";
  return r;
}

TEST(Document, SaveKeepsTheResultWithTheDesignAndReopeningRestoresIt) {
  const fs::path dir = fs::temp_directory_path() / ("sinew_doc_result_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto d = Document::open(shipped("tripod"));
  ASSERT_TRUE(d.ok());
  const std::string path = (dir / "walker.json").string();
  // saved without a result: none beside it
  ASSERT_TRUE(d->save(path).ok());
  EXPECT_FALSE(fs::exists(dir / "walker.result.json"));
  auto plain = Document::open(path);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->saved_result().record);

  // saved with its result: beside it, naming the robot file, restored by opening it
  const ResultRecord result = tripod_result();
  ASSERT_TRUE(d->save(path, &result).ok());
  EXPECT_EQ(result_path_beside(path), (dir / "walker.result.json").string());
  ASSERT_TRUE(fs::exists(dir / "walker.result.json"));
  auto back = Document::open(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  const SavedResult& kept = back->saved_result();
  ASSERT_TRUE(kept.record) << kept.problem;
  EXPECT_TRUE(kept.current) << "computed for the design as the file has it";
  EXPECT_EQ(kept.record->motor_names, result.motor_names);
  EXPECT_EQ(kept.record->keyframes, result.keyframes);
  EXPECT_EQ(kept.record->verdict, result.verdict);
  EXPECT_EQ(kept.record->robot_path, "walker.json");

  // the design changed and saved again without a result: the one beside it is an earlier version's
  back->edit("Young's modulus", [](RobotSpec& s) { s.material.youngs_modulus *= 2; }, 0);
  ASSERT_TRUE(back->save(path).ok());
  auto changed = Document::open(path);
  ASSERT_TRUE(changed.ok());
  ASSERT_TRUE(changed->saved_result().record);
  EXPECT_FALSE(changed->saved_result().current) << "not restored as if current";

  // saved unchanged: the result still names these bytes
  auto again = Document::open(path);
  ASSERT_TRUE(again->save(path, &result).ok());
  ASSERT_TRUE(again->save(path).ok());
  auto same = Document::open(path);
  ASSERT_TRUE(same.ok());
  EXPECT_TRUE(same->saved_result().current);
  fs::remove_all(dir);
}

TEST(Document, GaitSettingsThatDoNotReadBackAreRefused) {
  auto d = Document::open(shipped("tripod"));
  ASSERT_TRUE(d.ok());
  GaitSettings g = d->gaits().at("walk");
  g.target.kind = TargetPath::Kind::kPolyline;
  g.target.polyline = {Eigen::Vector2d::Zero()};  // one point is not a path
  const auto before = d->spec().gaits;
  EXPECT_FALSE(d->set_gait(g, "Target path").ok());
  EXPECT_EQ(d->spec().gaits, before);
  g.target.polyline.push_back({0.05, 0.01});
  ASSERT_TRUE(d->set_gait(g, "Target path").ok());
  EXPECT_EQ(d->gaits().at("walk").target.polyline.size(), 2u);
  d->undo();
  EXPECT_EQ(d->spec().gaits, before);
}

// editing one gait keeps every gait's other settings, the descriptions included
// (they were dropped: the gait type did not hold them); checked in the saved file
TEST(Document, EditingOneGaitKeepsEveryGaitsDescription) {
  const fs::path dir = fs::temp_directory_path() / ("sinew_doc_gait_desc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto d = Document::open(shipped("puppy"));
  ASSERT_TRUE(d.ok()) << d.error().message;
  GaitSettings g = d->gaits().at("walk");
  g.iterations = 3;
  ASSERT_TRUE(d->set_gait(g, "Gait settings").ok());
  const std::string path = (dir / "puppy.json").string();
  ASSERT_TRUE(d->save(path).ok());
  auto text = read_file(path);
  ASSERT_TRUE(text.ok());
  const auto gaits = nlohmann::json::parse(*text).at("gaits");
  EXPECT_EQ(gaits.at("walk").value("iterations", -1), 3);
  auto original = read_file(shipped("puppy"));
  ASSERT_TRUE(original.ok());
  const auto shipped_gaits = nlohmann::json::parse(*original).at("gaits");
  for (const char* name : {"walk", "incline", "turn"}) {
    const std::string want = shipped_gaits.at(name).value("description", "");
    EXPECT_FALSE(want.empty()) << name;
    EXPECT_EQ(gaits.at(name).value("description", ""), want) << name;
  }
  fs::remove_all(dir);
}


// markers: placed, renamed and deleted like cables, each an undo step; names m1, m2, ... as free
TEST(Document, MarkersAreEditedAndUndoneLikeCables) {
  auto d = Document::open(shipped("tripod"));
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_TRUE(d->spec().markers.empty());
  EXPECT_EQ(free_marker_name(d->spec()), "m1");
  d->edit("Add marker", [](RobotSpec& s) { s.markers.push_back({"m1", {0.01, 0.02, 0.03}}); }, 0);
  d->edit("Add marker", [](RobotSpec& s) { s.markers.push_back({"m2", {0.02, 0.02, 0.03}}); }, 0);
  EXPECT_EQ(free_marker_name(d->spec()), "m3");
  d->edit("Rename marker", [](RobotSpec& s) { s.markers[0].name = "head"; });
  EXPECT_EQ(free_marker_name(d->spec()), "m1");
  d->edit("Delete marker", [](RobotSpec& s) { s.markers.erase(s.markers.begin() + 1); }, 0);
  ASSERT_EQ(d->spec().markers.size(), 1u);
  d->undo();
  ASSERT_EQ(d->spec().markers.size(), 2u);
  EXPECT_EQ(d->spec().markers[1].name, "m2");
  d->undo();
  EXPECT_EQ(d->spec().markers[0].name, "m1");
  d->undo();
  d->undo();
  EXPECT_TRUE(d->spec().markers.empty());
  d->redo();
  ASSERT_EQ(d->spec().markers.size(), 1u);
  EXPECT_EQ(d->spec().markers[0].position[1], 0.02);
  // saved and read back with the robot
  const fs::path dir = fs::temp_directory_path() / (std::string("sinew_markers_") + std::to_string(getpid()));
  fs::create_directories(dir);
  ASSERT_TRUE(d->save((dir / "tripod.json").string()).ok());
  auto back = Document::open((dir / "tripod.json").string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->spec().markers, d->spec().markers);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sinew::ui
