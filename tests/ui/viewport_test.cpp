// The viewport without a display: marker labels moved apart, the motion shown whatever
// the tool while it plays, and a wireframe that reads on the background.
#include "ui/viewport.hpp"

#include <memory>

#include <gtest/gtest.h>

#include "mesh/primitives.hpp"
#include "model/compile.hpp"

namespace sinew::ui {
namespace {

bool overlap(const Eigen::Vector2f& p, const Eigen::Vector2f& ps, const Eigen::Vector2f& q, const Eigen::Vector2f& qs) {
  return p.x() < q.x() + qs.x() && q.x() < p.x() + ps.x() && p.y() < q.y() + qs.y() && q.y() < p.y() + ps.y();
}

TEST(SpreadLabels, LabelsApartStayBesideTheirPoints) {
  const std::vector<ScreenLabel> labels = {{{100, 100}, {60, 14}}, {{400, 300}, {60, 14}}};
  const auto at = spread_labels(labels);
  ASSERT_EQ(at.size(), 2u);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(at[i], labels[i].anchor + Eigen::Vector2f(7, -7));
}

// the calibration scenario's three markers a few pixels apart, with errors in their names:
// drawn where they were, they covered each other
TEST(SpreadLabels, CrowdedLabelsDoNotCoverEachOther) {
  std::vector<ScreenLabel> labels;
  for (int i = 0; i < 5; ++i) labels.push_back({{550.0f + 20 * i, 350.0f + 5 * i}, {70, 14}});
  const auto at = spread_labels(labels);
  ASSERT_EQ(at.size(), labels.size());
  EXPECT_EQ(at[0], labels[0].anchor + Eigen::Vector2f(7, -7));  // the first keeps its place
  for (size_t i = 0; i < at.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      EXPECT_FALSE(overlap(at[i], labels[i].size, at[j], labels[j].size)) << "labels " << j << " and " << i;
    EXPECT_LE((at[i] - labels[i].anchor).norm(), 8 * 14 + 10) << "label " << i << " stays near its point";
  }
}

// a motion of three states of a small box
std::shared_ptr<OptimizationSnapshot> box_motion(const Document& doc) {
  auto model = compile_model(doc.spec(), doc.mesh()->tets);
  EXPECT_TRUE(model.ok()) << model.error().message;
  auto s = std::make_shared<OptimizationSnapshot>();
  s->model = *model;
  auto tr = std::make_shared<Trajectory>();
  for (int k = 0; k < 3; ++k) tr->states.push_back(s->model->rest_positions());
  s->best = tr;
  return s;
}

Document box_design() {
  Document d = Document::blank("box");
  d.set_mesh(make_body_mesh(make_box_tets({0.04, 0.02, 0.02}, 2, 1, 1, Eigen::Vector3d::Zero()), std::nullopt, false), "Tetrahedralize");
  return d;
}

TEST(ShowsMotion, PlaybackShowsTheMotionWhateverTheTool) {
  const Document doc = box_design();
  const auto motion = box_motion(doc);
  EditorState st;
  EXPECT_FALSE(shows_motion(st, nullptr));
  for (Tool tool : {Tool::kNavigate, Tool::kRouteCable, Tool::kDrawPath, Tool::kSelectNodes, Tool::kPlaceMarker}) {
    st.tool = tool;
    st.playback = {};
    st.playback.playing = true;
    EXPECT_TRUE(shows_motion(st, motion.get())) << to_string(tool) << ": playing";
    st.playback.playing = false;
    st.playback.frame = 2;
    EXPECT_TRUE(shows_motion(st, motion.get())) << to_string(tool) << ": scrubbed";
  }
  // paused at its start, the tools that edit the body see the design
  st.playback = {};
  st.tool = Tool::kRouteCable;
  EXPECT_FALSE(shows_motion(st, motion.get()));
  st.tool = Tool::kNavigate;
  EXPECT_TRUE(shows_motion(st, motion.get()));
  // the scene draws it: the motion's body and no design cable handles
  st.tool = Tool::kRouteCable;
  st.playback.playing = true;
  DrawList with;
  build_scene(with, {doc, st, nullptr, motion.get(), nullptr, nullptr});
  EXPECT_FALSE(with.triangles.empty());
}

TEST(Wireframe, ReadsOnTheBackgroundAndOverTheBody) {
  EXPECT_GE(contrast_ratio(wire_color(false), kBackground), 4.5) << "the wireframe alone, on the dark background";
  EXPECT_GE(contrast_ratio(wire_color(true), Color{0.85f, 0.80f, 0.72f, 1}), 4.5) << "over the design's faces";
  EXPECT_GE(contrast_ratio(wire_color(true), Color{0.93f, 0.62f, 0.32f, 1}), 4.5) << "over the motion's faces";
  EXPECT_LT(contrast_ratio(Color{0.2f, 0.2f, 0.25f, 1}, kBackground), 1.5) << "the old colour did not read";
  const Document doc = box_design();
  EditorState st;
  st.view.show_tets = true;
  DrawList L;
  build_scene(L, {doc, st, nullptr, nullptr, nullptr, nullptr});
  DrawList plain;
  EditorState faces;
  build_scene(plain, {doc, faces, nullptr, nullptr, nullptr, nullptr});
  EXPECT_LT(L.triangles.size(), plain.triangles.size()) << "the wireframe draws edges, not the faces";
  int wire = 0;
  for (const Vertex& v : L.lines)
    if (Color{v.color[0], v.color[1], v.color[2], v.color[3]} == wire_color(false)) ++wire;
  EXPECT_GE(wire, 2 * 3 * 4 * static_cast<int>(doc.mesh()->tets.tets.rows())) << "every tet's edges, in the wire colour";
}

}  // namespace
}  // namespace sinew::ui
