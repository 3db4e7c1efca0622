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
