// The editor's state without a window: the playback clock, the shortcut keys,
// and which gait the panels work on.
#include "ui/editor_state.hpp"

#include <gtest/gtest.h>

#include "ui/keys.hpp"
#include "ui/panels/panels.hpp"

namespace sinew::ui {
namespace {

std::string shipped(const char* name) { return std::string(SINEW_SOURCE_DIR) + "/robots/" + name + ".json"; }

TEST(EditorPlayback, AdvancesInSimulatedTimeAndLoopsOrStops) {
  Playback p;
  p.playing = true;
  p.advance(0.25, 0.1, 10);  // 2.5 steps of 0.1 s
  EXPECT_EQ(p.frame, 2);
  EXPECT_NEAR(p.accum, 0.05, 1e-12);
  p.speed = 2;
  p.advance(0.4, 0.1, 10);  // 8 more steps: 10 wraps to 0
  EXPECT_EQ(p.frame, 0);
  p.loop = false;
  p.advance(5.0, 0.1, 10);
  EXPECT_EQ(p.frame, 9);
  EXPECT_FALSE(p.playing);
  p.frame = 50;  // a shorter motion
  p.advance(0, 0.1, 4);
  EXPECT_EQ(p.frame, 3);
}

TEST(KeyPresses, TellCtrlAndShiftApart) {
  KeyPresses k;
  EXPECT_TRUE(k.empty());
  k.add({Key::kS, true, true});
  k.add({Key::kN, false, false});
  EXPECT_TRUE(k.pressed(Key::kS, true));
  EXPECT_FALSE(k.pressed(Key::kS));
  EXPECT_TRUE(k.pressed_with_shift(Key::kS));
  EXPECT_TRUE(k.pressed(Key::kN));
  EXPECT_FALSE(k.pressed(Key::kN, true));
  k.clear();
  EXPECT_FALSE(k.pressed(Key::kN));
}

TEST(PanelVisibility, ListsEveryPanelOnce) {
  PanelVisibility v;
  const auto entries = v.entries();
  EXPECT_EQ(entries.size(), 14u);
  for (const auto& e : entries) *e.open = false;
  EXPECT_FALSE(v.body || v.material || v.cables || v.motors || v.path || v.gait || v.optimize || v.playback ||
               v.hardware || v.markers || v.calibrate || v.fields || v.log || v.help);
}

TEST(SelectedGait, FallsBackToWalkThenTheFirst) {
  auto d = Document::open(shipped("puppy"));
  ASSERT_TRUE(d.ok()) << d.error().message;
  Selection s;
  s.gait = "turn";
  EXPECT_EQ(selected_gait(*d, s).name, "turn");
  s.gait = "no such gait";
  EXPECT_EQ(selected_gait_name(*d, s), "walk");
  Document blank = Document::blank("b");
  EXPECT_EQ(selected_gait_name(blank, s), "walk") << "a new design has the paper's walk";
  const Document none;  // no gait at all
  EXPECT_EQ(selected_gait(none, s).name, "no such gait");  // nothing to fall back on: a default gait of that name
}

}  // namespace
}  // namespace sinew::ui
