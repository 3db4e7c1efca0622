// The floating panels at any window size: the right column stays against the right edge,
// the stack of Target path, Optimize and Playback fills the room between the menu bar and
// the status bar without overlapping, and every panel fits at 900 x 600.
#include "ui/panel_layout.hpp"

#include <gtest/gtest.h>

namespace sinew::ui {
namespace {

// the right column's defaults (ui/panels/{path,optimize,playback}_panel.cpp)
const PanelRect kPath{0, 20, 350, 215}, kOptimize{0, 237, 350, 330}, kPlayback{0, 569, 350, 207};

bool inside(const PanelRect& r, const DisplaySize& d) {
  return r.x >= 0 && r.x + r.w <= d.w + 1e-3f && r.y >= kMenuBarHeight - 1e-3f && r.y + r.h <= d.h - kStatusBarHeight + 1e-3f;
}

TEST(PanelLayout, AtTheDesignSizePanelsAreWhereTheyWereDesigned) {
  const DisplaySize d{1280, 800};
  EXPECT_EQ(default_panel_rect(kOptimize, true, d), (PanelRect{930, 237, 350, 330}));
  EXPECT_EQ(default_panel_rect({340, 560, 600, 200}, false, d), (PanelRect{340, 560, 600, 200}));
}

TEST(PanelLayout, TheRightColumnFollowsTheWindowAndFits) {
  for (const DisplaySize d : {DisplaySize{900, 600}, DisplaySize{1280, 800}, DisplaySize{1920, 1080}, DisplaySize{1024, 700}}) {
    const PanelRect p = default_panel_rect(kPath, true, d), o = default_panel_rect(kOptimize, true, d),
                    b = default_panel_rect(kPlayback, true, d);
    for (const PanelRect& r : {p, o, b}) {
      EXPECT_TRUE(inside(r, d)) << d.w << "x" << d.h << ": " << r.x << "," << r.y << " " << r.w << "x" << r.h;
      EXPECT_NEAR(r.x + r.w, d.w, 1e-3) << "against the right edge at " << d.w << "x" << d.h;
      EXPECT_GE(r.w, 0.75f * 350 - 1e-3f);
    }
    // a stack, top to bottom, without overlapping, the last one down to the status bar
    EXPECT_LE(p.y + p.h, o.y + 1e-3f);
    EXPECT_LE(o.y + o.h, b.y + 1e-3f);
    EXPECT_NEAR(b.y + b.h, d.h - kStatusBarHeight, 1e-3);
  }
  // at 900 x 600 the column is narrower and shorter: shrunk, not off-screen
  const PanelRect small = default_panel_rect(kPlayback, true, {900, 600});
  EXPECT_LT(small.w, 350);
  EXPECT_LT(small.h, 207);
  EXPECT_GT(small.x, 900 - 350 - 1);
}

TEST(PanelLayout, ALayoutSavedAtALargerWindowIsFittedIntoASmallerOne) {
  const DisplaySize d{900, 600};
  // the right column as saved at 1920 x 1080
  const PanelRect saved{1570, 700, 350, 356};
  const PanelRect f = fit_panel(saved, d);
  EXPECT_TRUE(inside(f, d));
  EXPECT_EQ(f.w, 350);
  EXPECT_EQ(f.x, 550) << "against the right edge";
  EXPECT_EQ(f.y + f.h, 576);
  // taller than the room: shrunk to it
  const PanelRect tall = fit_panel({0, 20, 420, 900}, d);
  EXPECT_EQ(tall.h, 556);
}

}  // namespace
}  // namespace sinew::ui
